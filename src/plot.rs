//! PNG plots: stress-strain overlays, log-log fits. Drawn with plotters into
//! a memory buffer with an embedded font (DejaVu Sans, see
//! `assets/fonts/DejaVu-LICENSE`), so the output does not depend on the
//! fonts a machine has. The drawing needs the `plots` feature (on by
//! default); without it [`write_png`] is an error that says so, and run
//! directories have no `stress_strain.png`. [`write_rgb`] (damage maps)
//! needs only the `png` crate.

use crate::analysis::fit::PowerLaw;
use crate::error::{Error, Result};

#[cfg(feature = "plots")]
use plotters::prelude::*;
use std::path::Path;

#[cfg(feature = "plots")]
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
#[cfg(feature = "plots")]
static REGISTER: std::sync::Once = std::sync::Once::new();

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A polyline.
    Line,
    /// Dots.
    Points,
}

/// One data series.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Line or dots.
    pub mark: Mark,
}

/// A figure with axes and series. With `log_axes`, the data are plotted as
/// log10 x against log10 y and the axis labels say so.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// Plot log10 of both coordinates.
    pub log_axes: bool,
    /// The series.
    pub series: Vec<Series>,
}

#[cfg(feature = "plots")]
const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(23, 190, 207),
];

fn draw_err<E: std::fmt::Debug>(path: &Path, e: E) -> Error {
    Error::io(path, std::io::Error::other(format!("cannot draw the plot: {e:?}")))
}

/// A series to draw: its index (its colour), itself, its points in plot coordinates.
#[cfg(feature = "plots")]
type Drawn<'a> = (usize, &'a Series, Vec<(f64, f64)>);

/// The corner of the plot whose box (the outer 45% of the width, 30% of the
/// height) holds the fewest data points, lines counted by their points:
/// where the legend hides the least.
#[cfg(feature = "plots")]
fn legend_corner(series: &[Drawn], [x0, x1, y0, y1]: [f64; 4]) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let inside = |&(x, y): &(f64, f64), right: bool, upper: bool| {
        let fx = (x - x0) / (x1 - x0);
        let fy = (y - y0) / (y1 - y0);
        (if right { fx > 0.55 } else { fx < 0.45 }) && (if upper { fy > 0.7 } else { fy < 0.3 })
    };
    corners
        .into_iter()
        .min_by_key(|&(_, right, upper)| {
            series
                .iter()
                .flat_map(|(_, _, p)| p.iter())
                .filter(|p| inside(p, right, upper))
                .count()
        })
        .map(|c| c.0)
        .expect("four corners")
}

/// Without the `plots` feature: the error that says the figure needs it.
#[cfg(not(feature = "plots"))]
pub fn write_png(_fig: &Figure, path: &Path, _width: u32, _height: u32) -> Result<()> {
    Err(draw_err(
        path,
        "this fracnet was built without the `plots` feature (plotters); build it with `--features plots`",
    ))
}

/// The embedded font, registered once as "sans-serif".
#[cfg(feature = "plots")]
fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Draws `fig` as a `width` x `height` PNG at `path`.
#[cfg(feature = "plots")]
pub fn write_png(fig: &Figure, path: &Path, width: u32, height: u32) -> Result<()> {
    register_font();
    let tr = |v: f64| if fig.log_axes { v.log10() } else { v };
    let series: Vec<Drawn> = fig
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let pts = s
                .points
                .iter()
                .filter(|(x, y)| !fig.log_axes || (*x > 0.0 && *y > 0.0))
                .map(|&(x, y)| (tr(x), tr(y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            (k, s, pts)
        })
        .collect();
    let all = series.iter().flat_map(|(_, _, p)| p.iter());
    let (mut x0, mut x1, mut y0, mut y1) = all.fold(
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if !(x0 < x1) {
        (x0, x1) = (x0.min(0.0) - 1.0, x1.max(0.0) + 1.0);
    }
    if !(y0 < y1) {
        (y0, y1) = (y0.min(0.0) - 1.0, y1.max(0.0) + 1.0);
    }
    let (dx, dy) = (0.05 * (x1 - x0), 0.05 * (y1 - y0));
    let mut buf = vec![0u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(path, e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&fig.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d((x0 - dx)..(x1 + dx), (y0 - dy)..(y1 + dy))
            .map_err(|e| draw_err(path, e))?;
        let (xl, yl) = if fig.log_axes {
            (format!("log10 {}", fig.x_label), format!("log10 {}", fig.y_label))
        } else {
            (fig.x_label.clone(), fig.y_label.clone())
        };
        let (xd, yd) = (tick_decimals(x1 - x0), tick_decimals(y1 - y0));
        let (xf, yf) = (move |v: &f64| format!("{v:.xd$}"), move |v: &f64| format!("{v:.yd$}"));
        chart
            .configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| draw_err(path, e))?;
        for (k, s, pts) in &series {
            let color = COLORS[k % COLORS.len()];
            let drawn = match s.mark {
                Mark::Line => chart.draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2))),
                Mark::Points => chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled()))),
            }
            .map_err(|e| draw_err(path, e))?;
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 4), (x + 16, y + 4)], color.filled()));
        }
        chart
            .configure_series_labels()
            .position(legend_corner(&series, [x0 - dx, x1 + dx, y0 - dy, y1 + dy]))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| draw_err(path, e))?;
        root.present().map_err(|e| draw_err(path, e))?;
    }
    write_rgb(path, width, height, &buf)
}

/// Decimals of the tick labels of an axis spanning `range`: enough for
/// ticks about a tenth of it apart (counts in the thousands get none, a
/// stress of a few hundredths three).
#[cfg(feature = "plots")]
fn tick_decimals(range: f64) -> usize {
    let step = range / 10.0;
    if step.is_finite() && step > 0.0 {
        (-step.log10().floor()).clamp(0.0, 8.0) as usize
    } else {
        1
    }
}

/// A picture with words around it: `title` in a band above, and below it a
/// key (a swatch of each colour and what it means) and `notes` (one line
/// each: the axes, the scale). Without the `plots` feature (no font) the
/// picture alone.
#[cfg(feature = "plots")]
pub fn annotated(
    img: &crate::render::Image,
    title: &str,
    key: &[([u8; 3], &str)],
    notes: &[String],
) -> crate::render::Image {
    register_font();
    let (head, line) = (34u32, 22u32);
    let foot = line * (1 + notes.len() as u32) + 8;
    let (w, h) = (img.width.max(480), head + img.height + foot);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    for r in 0..img.height as usize {
        let src = &img.rgb[3 * r * img.width as usize..3 * (r + 1) * img.width as usize];
        let at = 3 * ((head as usize + r) * w as usize);
        buf[at..at + src.len()].copy_from_slice(src);
    }
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let text = |s: &str, x: i32, y: i32, size: i32| {
            root.draw(&Text::new(
                s.to_string(),
                (x, y),
                ("sans-serif", size).into_font().color(&BLACK),
            ))
        };
        // A picture is still a picture if its words cannot be drawn.
        let _ = text(title, 8, 7, 20);
        let mut x = 8;
        let y = (head + img.height + 6) as i32;
        for (c, what) in key {
            let _ = root.draw(&Rectangle::new(
                [(x, y + 3), (x + 22, y + 13)],
                RGBColor(c[0], c[1], c[2]).filled(),
            ));
            let _ = root.draw(&Rectangle::new([(x, y + 3), (x + 22, y + 13)], BLACK));
            let _ = text(what, x + 28, y, 15);
            x += 28 + 8 * what.len() as i32 + 24;
        }
        for (k, n) in notes.iter().enumerate() {
            let _ = text(n, 8, y + line as i32 * (k as i32 + 1), 15);
        }
        let _ = root.present();
    }
    crate::render::Image {
        width: w,
        height: h,
        rgb: buf,
    }
}

/// Without the `plots` feature: the picture alone (no font to write with).
#[cfg(not(feature = "plots"))]
pub fn annotated(
    img: &crate::render::Image,
    _title: &str,
    _key: &[([u8; 3], &str)],
    _notes: &[String],
) -> crate::render::Image {
    img.clone()
}

/// Writes `rgb` (8-bit RGB, row by row from the top) as a `width` x `height` PNG.
pub fn write_rgb(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(|e| draw_err(path, e))?;
    w.write_image_data(rgb).map_err(|e| draw_err(path, e))?;
    Ok(())
}

/// The points (marked `label`) and the fitted line over its range, for
/// a log-log plot: the one drawing of a fit, in `fracnet analyze`, the
/// run analysis and the reproduction's figures.
pub fn power_law_series(fit: &PowerLaw, label: &str) -> Vec<Series> {
    let line = fit
        .range
        .iter()
        .map(|&x| (x, 10f64.powf(fit.intercept + fit.slope * x.log10())))
        .collect();
    vec![
        Series {
            label: label.to_string(),
            points: fit.points.iter().map(|p| (p[0], p[1])).collect(),
            mark: Mark::Points,
        },
        Series {
            label: format!("{label} fit, slope {:.3} +- {:.3}", fit.slope, fit.slope_stderr),
            points: line,
            mark: Mark::Line,
        },
    ]
}

#[cfg(all(test, feature = "plots"))]
mod legend_tests {
    use super::*;

    #[test]
    fn the_legend_goes_to_the_emptiest_corner() {
        let s = Series {
            label: "rising".into(),
            points: (0..=10).map(|k| (k as f64, k as f64)).collect(),
            mark: Mark::Line,
        };
        // A rising line fills the lower-left and upper-right corners.
        let drawn = vec![(0, &s, s.points.clone())];
        let corner = legend_corner(&drawn, [0.0, 10.0, 0.0, 10.0]);
        assert!(
            matches!(corner, SeriesLabelPosition::UpperLeft | SeriesLabelPosition::LowerRight),
            "{corner:?}"
        );
    }
}

#[cfg(all(test, feature = "plots"))]
mod tests {
    use super::tick_decimals;

    #[test]
    fn tick_labels_carry_the_decimals_their_spacing_needs() {
        // Broken bonds up to 3500: whole numbers.
        assert_eq!(tick_decimals(3500.0), 0);
        // A stress of a few hundredths: ticks 0.005 apart.
        assert_eq!(tick_decimals(0.045), 3);
        // Log10 axes over two decades.
        assert_eq!(tick_decimals(2.0), 1);
        // A flat series: the default.
        assert_eq!(tick_decimals(0.0), 1);
    }
}
