//! Prints the text and JSON report of a recording:
//! `cargo run -p sulky-signal --example summary -- FILE [UNIT]`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or("usage: summary FILE [UNIT]")?;
    let scale = args
        .next()
        .map_or(Ok(sulky_signal::Scale::G), |u| u.parse())?;
    let recording = sulky_signal::read(&path, &sulky_signal::ReadOptions::default())?;
    let options = sulky_signal::Options {
        scale,
        band_hz: Some((1.0, 10.0)),
        ..Default::default()
    };
    let report = sulky_signal::analyse(&recording, &options)?;
    print!("{}", report.to_text());
    println!("{}", report.to_json_string());
    Ok(())
}
