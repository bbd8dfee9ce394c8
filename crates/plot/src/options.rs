//! Image size, decimation and colour-scale settings.

/// How a heat map's values map to colours.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColourScale {
    /// Log10 when every finite value is positive and they span more than three decades
    /// (a resonance would otherwise leave everything else one colour), linear otherwise.
    #[default]
    Auto,
    /// Evenly spaced values.
    Linear,
    /// Evenly spaced decades; values that are not positive are drawn grey, as missing.
    Log10,
}

impl ColourScale {
    /// Whether values `z` are coloured by their logarithm under this setting.
    pub fn is_log(self, z: &[f64]) -> bool {
        match self {
            ColourScale::Linear => false,
            ColourScale::Log10 => true,
            ColourScale::Auto => {
                let mut finite = z.iter().copied().filter(|v| v.is_finite()).peekable();
                if finite.peek().is_none() {
                    return false;
                }
                let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
                lo > 0.0 && hi / lo > 1e3
            }
        }
    }
}

/// Size and level of detail of a chart. Every field has a documented default;
/// [`PlotOptions::validate`] says what is out of range (the chart functions call it too).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlotOptions {
    /// Image width in pixels. Default 1000.
    pub width: u32,
    /// Image height in pixels. Default 600. A time series with many panels is made taller
    /// so that each panel gets at least [`min_panel_height`](Self::min_panel_height).
    pub height: u32,
    /// The least height of one stacked time-series panel, in pixels. Default 160.
    pub min_panel_height: u32,
    /// Series with more finite points than this are reduced to the first, lowest, highest
    /// and last point of each pixel column before drawing; the picture is the same and a
    /// million points draw in milliseconds. Default 20 000.
    pub decimate_above: usize,
    /// How a heat map colours its values. Default [`ColourScale::Auto`].
    pub colour_scale: ColourScale,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            width: 1000,
            height: 600,
            min_panel_height: 160,
            decimate_above: 20_000,
            colour_scale: ColourScale::Auto,
        }
    }
}

/// The least width and height of an image, below which labels do not fit.
pub const MIN_SIZE: (u32, u32) = (400, 300);
/// The largest width or height of an image, also the limit for a grown time series.
pub const MAX_SIDE: u32 = 10_000;

impl PlotOptions {
    /// Checks that the sizes are within [`MIN_SIZE`] and [`MAX_SIDE`], that a panel is at least
    /// 100 px high and that decimation keeps at least 1000 points.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let side = |name: &'static str, value: u32, min: u32| {
            if (min..=MAX_SIDE).contains(&value) {
                Ok(())
            } else {
                Err(OptionsError::OutOfRange {
                    name,
                    value: value as usize,
                    min: min as usize,
                    max: MAX_SIDE as usize,
                })
            }
        };
        side("width", self.width, MIN_SIZE.0)?;
        side("height", self.height, MIN_SIZE.1)?;
        side("min_panel_height", self.min_panel_height, 100)?;
        if self.decimate_above < 1000 {
            return Err(OptionsError::OutOfRange {
                name: "decimate_above",
                value: self.decimate_above,
                min: 1000,
                max: usize::MAX,
            });
        }
        Ok(())
    }
}

/// A [`PlotOptions`] field out of range.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// A field outside `min..=max`.
    #[error("plot option `{name}` is {value}; it must be between {min} and {max}")]
    OutOfRange {
        /// The field's name.
        name: &'static str,
        /// Its value.
        value: usize,
        /// The least value allowed.
        min: usize,
        /// The largest value allowed.
        max: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::ColourScale;

    #[test]
    fn log_colours_for_positive_values_over_more_than_three_decades() {
        let auto = ColourScale::Auto;
        assert!(auto.is_log(&[0.0029, 1.0, 50.5]));
        assert!(auto.is_log(&[f64::NAN, 1e-3, 2.0, f64::INFINITY]));
        // Three decades exactly, a zero, a negative value, nothing finite: linear.
        assert!(!auto.is_log(&[1.0, 1000.0]));
        assert!(!auto.is_log(&[0.0, 1.0, 1e6]));
        assert!(!auto.is_log(&[-1.0, 1.0, 1e6]));
        assert!(!auto.is_log(&[f64::NAN]));
        assert!(!auto.is_log(&[]));
        assert!(ColourScale::Log10.is_log(&[1.0, 2.0]));
        assert!(!ColourScale::Linear.is_log(&[1e-9, 1e9]));
    }
}
