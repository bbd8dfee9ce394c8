//! Every chart rendered to a temporary folder and read back with the `png` decoder: the file
//! is a PNG of the asked size, it is not blank, its text is drawn, and bad input gives a
//! `PlotError` naming the file instead of a panic.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use sulky_plot::{
    ColourScale, Group, PlotError, PlotOptions, Series, bode, heat_map, heat_map_with, time_series,
    time_series_each, time_series_groups, time_series_with,
};

/// A decoded RGB image.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let i = (y * self.width + x) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// How many pixels in the rectangle are nearly black: text, not grid or data colours.
    fn ink(&self, x: std::ops::Range<usize>, y: std::ops::Range<usize>) -> usize {
        y.flat_map(|row| x.clone().map(move |col| (col, row)))
            .filter(|&(col, row)| self.pixel(col, row).iter().all(|&c| c < 90))
            .count()
    }

    fn distinct_colours(&self) -> usize {
        let mut colours: Vec<[u8; 3]> = self.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        colours.sort_unstable();
        colours.dedup();
        colours.len()
    }

    fn non_white_fraction(&self) -> f64 {
        let coloured = self
            .rgb
            .chunks(3)
            .filter(|c| c.iter().any(|&v| v < 250))
            .count();
        coloured as f64 / (self.width * self.height) as f64
    }
}

/// Reads a PNG back, checking its signature.
fn read_png(path: &Path) -> Image {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    rgb.truncate(info.buffer_size());
    Image {
        width: info.width as usize,
        height: info.height as usize,
        rgb,
    }
}

/// A drawn chart: a PNG of the asked size, not blank, with its title and y labels in ink.
fn assert_chart(path: &Path, width: usize, height: usize) -> Image {
    let image = read_png(path);
    assert_eq!((image.width, image.height), (width, height));
    assert!(
        image.distinct_colours() > 30,
        "{} looks blank",
        path.display()
    );
    let coverage = image.non_white_fraction();
    assert!(
        (0.02..0.95).contains(&coverage),
        "{}: {coverage} of the pixels are coloured",
        path.display()
    );
    // The title sits in the top strip, tick labels and the y description at the left.
    assert!(
        image.ink(0..width, 0..44) > 100,
        "no title in {}",
        path.display()
    );
    assert!(
        image.ink(0..70, 44..height) > 200,
        "no y labels in {}",
        path.display()
    );
    image
}

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn samples(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

#[test]
fn time_series_stacks_one_panel_per_series() {
    let tmp = dir();
    let path = tmp.path().join("overview.png");
    let t = samples(2000, 1e-3);
    let theta: Vec<f64> = t
        .iter()
        .map(|t| (-t).exp() * (2.0 * PI * 3.0 * t).sin())
        .collect();
    let x1: Vec<f64> = t
        .iter()
        .map(|t| 0.01 * (2.0 * PI * 5.0 * t).cos())
        .collect();
    let report = time_series(
        &path,
        "Two coordinates",
        "t [s]",
        &[
            Series::new("theta", "rad", &t, &theta),
            Series::new("x1", "m", &t, &x1),
        ],
    )
    .unwrap();
    assert_eq!(report.path, path);
    assert_eq!((report.points, report.skipped), (4000, 0));
    let image = assert_chart(&path, 1000, 600);
    // Both panels hold data in their own colour.
    let blue = (0..image.height)
        .filter(|&y| (0..image.width).any(|x| image.pixel(x, y) == [0, 92, 171]))
        .count();
    let orange = (0..image.height)
        .filter(|&y| (0..image.width).any(|x| image.pixel(x, y) == [214, 96, 0]))
        .count();
    assert!(
        blue > 50 && orange > 50,
        "{blue} blue and {orange} orange rows"
    );
}

#[test]
fn groups_overlay_their_series_on_one_axis_with_the_legend_above() {
    let tmp = dir();
    let path = tmp.path().join("groups.png");
    let t = samples(1000, 1e-3);
    let wave = |a: f64, p: f64| -> Vec<f64> {
        t.iter()
            .map(|t| a * (2.0 * PI * 3.0 * t + p).sin())
            .collect()
    };
    let (passive, optimal, force) = (wave(0.4, 0.0), wave(0.3, 1.0), wave(40.0, 2.0));
    let report = time_series_groups(
        &path,
        "Overlaid",
        "t [s]",
        &[
            Group::labelled("F [N]", vec![Series::new("F", "N", &t, &force)]),
            Group::labelled(
                "theta [rad]",
                vec![
                    Series::new("passive", "", &t, &passive).with_colour(7),
                    Series::new("optimal", "", &t, &optimal).with_colour(0),
                ],
            ),
        ],
    )
    .unwrap();
    assert_eq!((report.points, report.skipped), (3000, 0));
    let image = assert_chart(&path, 1000, 600);
    let rows_with = |colour: [u8; 3], rows: std::ops::Range<usize>| {
        rows.filter(|&y| (0..image.width).any(|x| image.pixel(x, y) == colour))
            .count()
    };
    // The lower panel holds both responses, at one scale: grey and blue in the same rows.
    let lower = image.height / 2 + 40..image.height - 60;
    assert!(rows_with([72, 72, 72], lower.clone()) > 50);
    assert!(rows_with([0, 92, 171], lower) > 50);
    // The legend sits in a strip above the lower plot: ink there, left of the data.
    let strip_ink = (image.height / 2 - 20..image.height / 2 + 40)
        .filter(|&y| (80..400).any(|x| image.pixel(x, y)[0] < 90))
        .count();
    assert!(strip_ink > 5, "no legend above the lower plot");
}

#[test]
fn a_panel_too_short_for_its_label_gets_it_above_the_plot() {
    let tmp = dir();
    let path = tmp.path().join("short.png");
    let t = samples(100, 0.01);
    let name = "a rather long description of what is plotted here";
    let options = PlotOptions {
        width: 640,
        height: 300,
        ..PlotOptions::default()
    };
    time_series_with(&path, "", "t", &[Series::new(name, "m", &t, &t)], &options).unwrap();
    let image = read_png(&path);
    // Text in the strip at the top, over the plot's left edge, not inside the plot.
    let top_ink = (0..40)
        .filter(|&y| (60..500).any(|x| image.pixel(x, y).iter().all(|&c| c < 90)))
        .count();
    assert!(top_ink > 5, "the description is not above the plot");
}

#[test]
fn time_series_each_writes_one_file_per_series() {
    let tmp = dir();
    let t = samples(100, 0.01);
    let a: Vec<f64> = t.iter().map(|t| t * t).collect();
    let b: Vec<f64> = t.iter().map(|t| -t).collect();
    let reports = time_series_each(
        tmp.path(),
        "Model",
        "t [s]",
        &[
            Series::new("theta", "rad", &t, &a),
            Series::new("x[2]", "m", &t, &b),
        ],
    )
    .unwrap();
    let paths: Vec<PathBuf> = reports.iter().map(|r| r.path.clone()).collect();
    assert_eq!(
        paths,
        [tmp.path().join("theta.png"), tmp.path().join("x_2_.png")]
    );
    for path in &paths {
        assert_chart(path, 1000, 600);
    }
}

#[test]
fn two_names_for_one_file_are_refused_before_writing() {
    let tmp = dir();
    let t = [0.0, 1.0];
    let err = time_series_each(
        tmp.path(),
        "",
        "t",
        &[
            Series::new("a b", "", &t, &t),
            Series::new("a_b", "", &t, &t),
        ],
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::FileNameClash { .. }), "{err}");
    assert!(err.to_string().contains("a_b.png"), "{err}");
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

#[test]
fn many_panels_make_the_image_taller() {
    let tmp = dir();
    let path = tmp.path().join("tall.png");
    let t = samples(50, 1.0);
    let ys: Vec<Vec<f64>> = (0..6)
        .map(|k| t.iter().map(|t| (t * f64::from(k)).sin()).collect())
        .collect();
    let names: Vec<String> = (0..6).map(|k| format!("q{k}")).collect();
    let series: Vec<Series<'_>> = names
        .iter()
        .zip(&ys)
        .map(|(name, y)| Series::new(name, "m", &t, y))
        .collect();
    time_series(&path, "Six", "t [s]", &series).unwrap();
    // A 44 px title, six panels of at least 160 px, 56 px of x labels.
    assert_chart(&path, 1000, 44 + 6 * 160 + 56);

    let names: Vec<String> = (0..100).map(|k| format!("q{k}")).collect();
    let series: Vec<Series<'_>> = names.iter().map(|n| Series::new(n, "", &t, &t)).collect();
    let err = time_series(&path, "Too many", "t", &series).unwrap_err();
    assert!(
        matches!(err, PlotError::TooManyPanels { count: 100, .. }),
        "{err}"
    );
}

#[test]
fn non_finite_points_are_gaps_and_counted() {
    let tmp = dir();
    let path = tmp.path().join("gaps.png");
    let t = samples(1000, 1e-3);
    let mut y: Vec<f64> = t.iter().map(|t| (10.0 * t).sin()).collect();
    y[100] = f64::NAN;
    y[500..520].fill(f64::INFINITY);
    let mut x = t.clone();
    x[900] = f64::NAN;
    let report = time_series(&path, "Gaps", "t [s]", &[Series::new("y", "", &x, &y)]).unwrap();
    assert_eq!(report.skipped, 22);
    assert_eq!(report.points, 978);
    let image = assert_chart(&path, 1000, 600);
    // The note "22 non-finite points not drawn" is drawn in a strip above the plot.
    assert!(image.non_white_fraction() > 0.02);
}

#[test]
fn constant_and_tiny_data_get_a_readable_range() {
    let tmp = dir();
    let t = samples(100, 0.1);
    let flat = vec![3.5; 100];
    let zero = vec![0.0; 100];
    let tiny: Vec<f64> = t.iter().map(|t| 1e-17 * t).collect();
    let path = tmp.path().join("flat.png");
    time_series(
        &path,
        "Flat",
        "t [s]",
        &[
            Series::new("flat", "m", &t, &flat),
            Series::new("zero", "m", &t, &zero),
            Series::new("tiny", "m", &t, &tiny),
        ],
    )
    .unwrap();
    assert_chart(&path, 1000, 600);

    // One point, and every sample at one instant.
    let path = tmp.path().join("point.png");
    time_series(&path, "Point", "t", &[Series::new("p", "", &[2.0], &[1.0])]).unwrap();
    assert_chart(&path, 1000, 600);
    let path = tmp.path().join("instant.png");
    time_series(
        &path,
        "Instant",
        "t",
        &[Series::new("p", "", &[2.0, 2.0, 2.0], &[1.0, 2.0, 3.0])],
    )
    .unwrap();
    assert_chart(&path, 1000, 600);
}

#[test]
fn extreme_values_do_not_panic() {
    let tmp = dir();
    let path = tmp.path().join("extreme.png");
    let t = [0.0, 1.0, 2.0, 3.0];
    let huge = [-f64::MAX, f64::MAX, 0.0, 1e300];
    let small = [1e-300, 2e-300, 3e-300, 5e-324];
    time_series(
        &path,
        "Extreme",
        "t",
        &[
            Series::new("huge", "", &t, &huge),
            Series::new("small", "", &t, &small),
        ],
    )
    .unwrap();
    assert_chart(&path, 1000, 600);
}

#[test]
fn a_million_points_are_decimated_per_pixel_column() {
    let tmp = dir();
    let path = tmp.path().join("million.png");
    let n = 1_000_000;
    let t = samples(n, 1e-5);
    let mut y: Vec<f64> = t.iter().map(|t| (2.0 * PI * 50.0 * t).sin()).collect();
    // One spike that survives only if every column keeps its extremes.
    y[654_321] = 4.0;
    let started = std::time::Instant::now();
    let report = time_series(
        &path,
        "A million",
        "t [s]",
        &[Series::new("a", "m/s²", &t, &y)],
    )
    .unwrap();
    let took = started.elapsed();
    assert_eq!(report.points, n);
    let image = assert_chart(&path, 1000, 600);
    // The spike is the top of the data range: some blue reaches the top of the plot.
    let top_rows = (44..80)
        .filter(|&row| (0..image.width).any(|x| image.pixel(x, row) == [0, 92, 171]))
        .count();
    assert!(top_rows > 0, "the spike was lost");
    assert!(took.as_secs_f64() < 20.0, "a million points took {took:?}");
}

#[test]
fn empty_input_is_an_error_naming_the_file() {
    let tmp = dir();
    let path = tmp.path().join("empty.png");
    let err = time_series(&path, "", "t", &[]).unwrap_err();
    assert!(matches!(err, PlotError::Empty { .. }), "{err}");
    assert!(err.to_string().contains("empty.png"), "{err}");
    assert_eq!(err.path(), path);

    let err = time_series(&path, "", "t", &[Series::new("q", "", &[], &[])]).unwrap_err();
    assert!(
        err.to_string().contains("series `q` has no points"),
        "{err}"
    );

    let nan = [f64::NAN; 3];
    let err = time_series(
        &path,
        "",
        "t",
        &[Series::new("q", "", &[0.0, 1.0, 2.0], &nan)],
    )
    .unwrap_err();
    assert!(err.to_string().contains("no finite points"), "{err}");

    let err =
        time_series(&path, "", "t", &[Series::new("q", "", &[0.0, 1.0], &[1.0])]).unwrap_err();
    assert!(
        matches!(
            err,
            PlotError::LengthMismatch {
                expected: 2,
                found: 1,
                ..
            }
        ),
        "{err}"
    );
    assert!(!path.exists());
}

#[test]
fn options_are_checked_and_used() {
    let tmp = dir();
    let path = tmp.path().join("small.png");
    let t = samples(10, 1.0);
    let options = PlotOptions {
        width: 640,
        height: 400,
        ..PlotOptions::default()
    };
    time_series_with(
        &path,
        "Small",
        "t",
        &[Series::new("q", "", &t, &t)],
        &options,
    )
    .unwrap();
    assert_chart(&path, 640, 400);

    let bad = PlotOptions {
        width: 10,
        ..PlotOptions::default()
    };
    let err = time_series_with(&path, "", "t", &[Series::new("q", "", &t, &t)], &bad).unwrap_err();
    assert!(matches!(err, PlotError::Options { .. }), "{err}");
    assert!(err.to_string().contains("`width` is 10"), "{err}");
}

#[test]
fn a_missing_folder_is_an_io_error_naming_the_file() {
    let tmp = dir();
    let path = tmp.path().join("no-such-folder").join("plot.png");
    let t = [0.0, 1.0];
    let err = time_series(&path, "", "t", &[Series::new("q", "", &t, &t)]).unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err}");
    assert!(err.to_string().contains("plot.png"), "{err}");
}

/// |H| and phase of a damped single-degree-of-freedom system, natural frequency 5 Hz.
fn sdof(f: &[f64]) -> (Vec<f64>, Vec<f64>) {
    f.iter()
        .map(|&f| {
            let r = f / 5.0;
            let (re, im) = (1.0 - r * r, 0.1 * r);
            (1.0 / re.hypot(im), -im.atan2(re).to_degrees())
        })
        .unzip()
}

#[test]
fn bode_draws_magnitude_over_phase() {
    let tmp = dir();
    let path = tmp.path().join("bode.png");
    let f: Vec<f64> = (0..300)
        .map(|i| 10f64.powf(-1.0 + 3.0 * f64::from(i) / 299.0))
        .collect();
    let (mag, phase) = sdof(&f);
    let report = bode(&path, "SDOF", &f, &mag, &phase).unwrap();
    assert_eq!((report.points, report.skipped), (300, 0));
    let image = assert_chart(&path, 1000, 600);
    // Magnitude in the upper panel, phase in the lower, each in its colour.
    let rows_with = |colour: [u8; 3]| -> Vec<usize> {
        (0..image.height)
            .filter(|&y| (0..image.width).any(|x| image.pixel(x, y) == colour))
            .collect()
    };
    let magnitude = rows_with([0, 92, 171]);
    let phase = rows_with([214, 96, 0]);
    assert!(magnitude.iter().max() < phase.iter().min());
}

#[test]
fn bode_skips_what_has_no_logarithm() {
    let tmp = dir();
    let path = tmp.path().join("bode-gaps.png");
    let f = [-1.0, 0.0, 1.0, 2.0, 5.0, 10.0, f64::NAN, 20.0];
    let (mut mag, phase) = sdof(&f);
    mag[3] = 0.0;
    let report = bode(&path, "Gaps", &f, &mag, &phase).unwrap();
    assert_eq!(report.skipped, 4);
    assert_chart(&path, 1000, 600);

    // One frequency alone still gets a decade around it.
    let path = tmp.path().join("bode-one.png");
    bode(&path, "One", &[5.0], &[2.0], &[-90.0]).unwrap();
    assert_chart(&path, 1000, 600);
}

#[test]
fn bode_errors() {
    let tmp = dir();
    let path = tmp.path().join("bode-bad.png");
    let err = bode(&path, "", &[], &[], &[]).unwrap_err();
    assert!(matches!(err, PlotError::Empty { .. }), "{err}");
    let err = bode(&path, "", &[1.0, 2.0], &[1.0], &[0.0, 0.0]).unwrap_err();
    assert!(
        err.to_string()
            .contains("magnitude has 1 values, expected 2"),
        "{err}"
    );
    let err = bode(&path, "", &[1.0, 2.0], &[0.0, -1.0], &[0.0, 0.0]).unwrap_err();
    assert!(
        err.to_string().contains("magnitude has no positive"),
        "{err}"
    );
    let err = bode(&path, "", &[-1.0, 0.0], &[1.0, 1.0], &[0.0, 0.0]).unwrap_err();
    assert!(matches!(err, PlotError::Empty { .. }), "{err}");
}

/// The bright end of viridis (yellow) and the dark end (purple), within a tolerance.
fn is_yellow(p: [u8; 3]) -> bool {
    p[0] > 220 && p[1] > 200 && p[2] < 90
}

fn is_purple(p: [u8; 3]) -> bool {
    p[0] < 100 && p[1] < 40 && p[2] > 60 && p[2] < 120
}

#[test]
fn heat_map_rows_are_y_and_columns_are_x() {
    let tmp = dir();
    let x: Vec<f64> = (0..20).map(f64::from).collect();
    let y: Vec<f64> = (0..10).map(|j| f64::from(j) * 0.5).collect();

    // z grows with x: purple on the left of the middle row, yellow on the right.
    let z: Vec<f64> = y.iter().flat_map(|_| x.iter().copied()).collect();
    let path = tmp.path().join("along-x.png");
    let report = heat_map(&path, "Along x", "a [m]", &x, "b [s]", &y, "z", &z).unwrap();
    assert_eq!((report.points, report.skipped), (200, 0));
    let image = assert_chart(&path, 1000, 600);
    let row = image.height / 2;
    let first = |f: fn([u8; 3]) -> bool| (0..image.width).find(|&c| f(image.pixel(c, row)));
    let (purple, yellow) = (first(is_purple).unwrap(), first(is_yellow).unwrap());
    assert!(purple < yellow, "purple at {purple}, yellow at {yellow}");

    // z grows with y: yellow at the top of a middle column, purple at the bottom.
    let z: Vec<f64> = y.iter().flat_map(|&b| x.iter().map(move |_| b)).collect();
    let path = tmp.path().join("along-y.png");
    heat_map(&path, "Along y", "a [m]", &x, "b [s]", &y, "z", &z).unwrap();
    let image = read_png(&path);
    let col = image.width / 3;
    let first = |f: fn([u8; 3]) -> bool| (0..image.height).find(|&r| f(image.pixel(col, r)));
    let (purple, yellow) = (first(is_purple).unwrap(), first(is_yellow).unwrap());
    assert!(yellow < purple, "yellow at {yellow}, purple at {purple}");
}

#[test]
fn heat_map_handles_nan_cells_constant_z_and_one_cell() {
    let tmp = dir();
    let x = [1.0, 2.0, 4.0, 8.0];
    let y = [10.0, 20.0, 30.0];
    let mut z: Vec<f64> = (0..12).map(f64::from).collect();
    z[5] = f64::NAN;
    let path = tmp.path().join("nan.png");
    let report = heat_map(&path, "NaN", "x", &x, "y", &y, "z", &z).unwrap();
    assert_eq!((report.points, report.skipped), (11, 1));
    let image = assert_chart(&path, 1000, 600);
    let grey = image
        .rgb
        .chunks(3)
        .filter(|c| c == &[205, 205, 205])
        .count();
    assert!(grey > 1000, "{grey} grey pixels");

    let path = tmp.path().join("constant.png");
    heat_map(&path, "Constant", "x", &x, "y", &y, "z", &[2.5; 12]).unwrap();
    assert_chart(&path, 1000, 600);

    let path = tmp.path().join("one.png");
    let options = PlotOptions {
        width: 800,
        height: 500,
        ..PlotOptions::default()
    };
    heat_map_with(
        &path,
        "One",
        "x",
        &[0.0],
        "y",
        &[3.0],
        "z",
        &[1.0],
        &options,
    )
    .unwrap();
    assert_chart(&path, 800, 500);
}

#[test]
fn values_over_many_decades_are_coloured_by_their_logarithm() {
    let tmp = dir();
    // z = 10^a over a = 0..5: on a log scale the colour changes evenly across the map, so
    // the middle column is viridis' middle (teal); on a linear one it would be purple.
    let x: Vec<f64> = (0..=50).map(|i| f64::from(i) / 10.0).collect();
    let y = [0.0, 1.0];
    let z: Vec<f64> = y
        .iter()
        .flat_map(|_| x.iter().map(|a| 10f64.powf(*a)))
        .collect();
    let path = tmp.path().join("log.png");
    let report = heat_map(&path, "Log", "a", &x, "b", &y, "z [m]", &z).unwrap();
    assert_eq!(report.skipped, 0);
    let image = assert_chart(&path, 1000, 600);
    let middle = image.pixel(460, image.height / 2);
    assert!(
        middle[1] > 120 && middle[2] > 110 && middle[0] < 90,
        "{middle:?} is not teal"
    );
    let linear = PlotOptions {
        colour_scale: ColourScale::Linear,
        ..PlotOptions::default()
    };
    let path = tmp.path().join("linear.png");
    heat_map_with(&path, "Linear", "a", &x, "b", &y, "z [m]", &z, &linear).unwrap();
    let image = read_png(&path);
    assert!(is_purple(image.pixel(460, image.height / 2)));

    // Forced onto a log scale, values that are not positive are grey and counted.
    let mut z = z;
    z[0] = 0.0;
    z[1] = -1.0;
    let log = PlotOptions {
        colour_scale: ColourScale::Log10,
        ..PlotOptions::default()
    };
    let path = tmp.path().join("forced.png");
    let report = heat_map_with(&path, "Forced", "a", &x, "b", &y, "z", &z, &log).unwrap();
    assert_eq!(report.skipped, 2);
    let err = heat_map_with(&path, "", "a", &[1.0], "b", &[1.0], "z", &[0.0], &log).unwrap_err();
    assert!(
        err.to_string().contains("no positive finite value"),
        "{err}"
    );
}

#[test]
fn heat_map_errors() {
    let tmp = dir();
    let path = tmp.path().join("bad.png");
    let err = heat_map(&path, "", "k [N/m]", &[], "c", &[1.0], "z", &[]).unwrap_err();
    assert!(err.to_string().contains("no k values"), "{err}");
    let err = heat_map(
        &path,
        "",
        "k [N/m]",
        &[1.0, 1.0],
        "c",
        &[1.0],
        "z",
        &[0.0, 0.0],
    )
    .unwrap_err();
    assert!(
        matches!(err, PlotError::NotIncreasing { index: 1, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("k values must be finite"), "{err}");
    let err = heat_map(
        &path,
        "",
        "k",
        &[1.0, f64::NAN],
        "c",
        &[1.0],
        "z",
        &[0.0, 0.0],
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::NotIncreasing { .. }), "{err}");
    let err = heat_map(
        &path,
        "",
        "k",
        &[1.0, 2.0],
        "c",
        &[1.0, 2.0],
        "z",
        &[0.0; 3],
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            PlotError::LengthMismatch {
                expected: 4,
                found: 3,
                ..
            }
        ),
        "{err}"
    );
    let err = heat_map(&path, "", "k", &[1.0], "c", &[1.0], "z", &[f64::NAN]).unwrap_err();
    assert!(err.to_string().contains("z has no finite value"), "{err}");
    assert!(!path.exists());
}

#[test]
fn a_large_sweep_renders() {
    let tmp = dir();
    let path = tmp.path().join("large.png");
    let x: Vec<f64> = (0..600).map(f64::from).collect();
    let y: Vec<f64> = (0..400).map(f64::from).collect();
    let z: Vec<f64> = y
        .iter()
        .flat_map(|&b| x.iter().map(move |&a| (a / 50.0).sin() * (b / 40.0).cos()))
        .collect();
    heat_map(&path, "Large", "x", &x, "y", &y, "z", &z).unwrap();
    assert_chart(&path, 1000, 600);
}

#[test]
fn a_grid_reaching_the_largest_doubles_renders() {
    let tmp = dir();
    let path = tmp.path().join("wide-grid.png");
    let x = [-f64::MAX, 0.0, f64::MAX];
    let y = [1.0, 2.0];
    let z = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    heat_map(&path, "Wide", "x", &x, "y", &y, "z", &z).unwrap();
    assert_chart(&path, 1000, 600);
}
