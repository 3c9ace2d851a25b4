//! The self-contained HTML report of a design run (`--report FILE`): the presentation kit's
//! (`exoforge_present::design_report`, shared with the studio), and its line chart for the
//! hydraulic report.

pub use exoforge_present::design_report::{render, sensitivity_html};
pub(super) use exoforge_present::escape as esc;
use exoforge_present::plot::{self, RGBColor};

pub(super) type Series<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

/// The kit's line chart over `(label, colour, points)` series.
pub(super) fn line_chart(
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
) -> Result<String, String> {
    let s: Vec<plot::Series> = series
        .iter()
        .map(|(label, color, points)| plot::Series {
            label: label.to_string(),
            points: points.clone(),
            color,
        })
        .collect();
    plot::lines(title, x_desc, y_desc, &s, false).map_err(|e| e.to_string())
}
