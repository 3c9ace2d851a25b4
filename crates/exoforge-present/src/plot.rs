//! SVG plots as strings (plotters' SVG backend): line charts (linear or logarithmic x, so
//! also Bode plots), a motor's operating points over its torque–speed envelope, the candidates'
//! mass-vs-margin scatter with the Pareto front, equal-mass histograms and a grid of margins
//! (which check binds where). Every text drawn is escaped by plotters' SVG backend; the texts of
//! [`histogram`] and [`margin_grid`] are escaped here.

use crate::escape;
use plotters::prelude::*;
pub use plotters::style::RGBColor;

/// Distinct colours for series (matplotlib's tab10).
pub const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// One line of a chart.
pub struct Series<'a> {
    /// Legend text (escaped when drawn).
    pub label: String,
    /// (x, y) points in the axes' units, drawn in order; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub color: &'a RGBColor,
}

/// A plot that could not be drawn (plotters' message).
#[derive(Debug, Clone, PartialEq)]
pub struct PlotError(pub String);

impl std::fmt::Display for PlotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "plot: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError(e.to_string())
}

/// The finite bounds of `values`, padded by 8 % (−1..1 when there is none).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    (lo - pad, hi + pad)
}

/// A line chart, 720 × 340 px; `log_x` for frequency axes (Bode plots: gain in dB and phase
/// against log frequency). Non-finite points are skipped.
pub fn lines(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_x: bool,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 340)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let (mut x0, mut x1) = range(
            series
                .iter()
                .flat_map(|s| s.points.iter().filter(finite).map(|p| p.0)),
        );
        let (y0, y1) = range(
            series
                .iter()
                .flat_map(|s| s.points.iter().filter(finite).map(|p| p.1)),
        );
        if log_x {
            // No padding on a log axis: the data's own decades.
            let xs = series
                .iter()
                .flat_map(|s| s.points.iter().filter(finite).map(|p| p.0))
                .filter(|x| *x > 0.0);
            let (lo, hi) = xs.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
            (x0, x1) = if lo.is_finite() && hi > lo {
                (lo, hi)
            } else {
                (1e-3, 1.0)
            };
        }
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc(x_label)
                    .y_desc(y_label)
                    .draw()
                    .map_err(err)?;
                for s in series {
                    let color = *s.color;
                    chart
                        .draw_series(LineSeries::new(
                            s.points
                                .iter()
                                .copied()
                                .filter(|p| p.0.is_finite() && p.1.is_finite()),
                            color.stroke_width(2),
                        ))
                        .map_err(err)?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(err)?;
            }};
        }
        if log_x {
            draw!(builder
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(err)?);
        } else {
            draw!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?);
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A motor's operating points (ω_m rad/s, τ_m N·m) over the cycle, with the linear envelope
/// |τ/T_s + ω/ω₀| = 1 at the supply voltage (`envelope` = (T_s N·m, ω₀ rad/s)) and ± the
/// maximum continuous torque.
pub fn operating_points(
    title: &str,
    points: &[(f64, f64)],
    envelope: Option<(f64, f64)>,
    continuous_nm: Option<f64>,
) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 380)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (wmax, tmax) = points.iter().fold((0.0f64, 0.0f64), |(w, t), p| {
            (w.max(p.0.abs()), t.max(p.1.abs()))
        });
        let (w_lim, t_lim) = match envelope {
            Some((ts, w0)) => (w0.max(wmax) * 1.1, (ts.min(4.0 * tmax)).max(tmax) * 1.2),
            None => (wmax * 1.2 + 1e-9, tmax * 1.2 + 1e-9),
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-w_lim..w_lim, -t_lim..t_lim)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("motor speed ω_m (rad/s)")
            .y_desc("motor torque τ_m (N·m)")
            .draw()
            .map_err(err)?;
        if let Some((ts, w0)) = envelope {
            for sign in [1.0, -1.0] {
                let line = [
                    (-w_lim, ts * (sign + w_lim / w0)),
                    (w_lim, ts * (sign - w_lim / w0)),
                ];
                let s = chart
                    .draw_series(LineSeries::new(line, RED.stroke_width(2)))
                    .map_err(err)?;
                if sign > 0.0 {
                    s.label("envelope at the supply voltage").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2))
                    });
                }
            }
        }
        if let Some(tc) = continuous_nm {
            for sign in [1.0, -1.0] {
                let s = chart
                    .draw_series(LineSeries::new(
                        [(-w_lim, sign * tc), (w_lim, sign * tc)],
                        BLUE.stroke_width(1),
                    ))
                    .map_err(err)?;
                if sign > 0.0 {
                    s.label("± max. continuous torque")
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
                }
            }
        }
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&(w, t)| Circle::new((w, t), 3, BLACK.filled())),
            )
            .map_err(err)?
            .label("operating points over the cycle")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLACK.filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

/// One joint's candidates for [`mass_margin`]: name, colour, passing (mass kg, margin) points,
/// rejected ones, and the Pareto front (drawn as a line, sorted by mass).
pub struct CandidateGroup {
    /// The joint's name, in the legend.
    pub name: String,
    /// The group's colour.
    pub color: RGBColor,
    /// Candidates passing every check: (motor + gearbox mass kg, smallest margin).
    pub passing: Vec<(f64, f64)>,
    /// Rejected candidates: (mass kg, smallest margin).
    pub rejected: Vec<(f64, f64)>,
    /// The Pareto front's (mass kg, margin) points, sorted by mass.
    pub pareto: Vec<(f64, f64)>,
}

/// Every candidate's motor + gearbox mass against its smallest margin (clipped to ±1), the
/// passing ones as triangles, the rejected faint, each joint's Pareto front as a line.
pub fn mass_margin(title: &str, groups: &[CandidateGroup]) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let all = groups
            .iter()
            .flat_map(|g| g.passing.iter().chain(&g.rejected));
        let (x0, x1) = range(all.map(|p| p.0));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0.max(0.0)..x1, -1.05f64..1.05f64)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("motor + gearbox mass (kg)")
            .y_desc("smallest margin (clipped to ±1)")
            .draw()
            .map_err(err)?;
        for g in groups {
            let c = g.color;
            chart
                .draw_series(
                    g.rejected
                        .iter()
                        .map(|&p| Circle::new(p, 2, c.mix(0.25).filled())),
                )
                .map_err(err)?;
            chart
                .draw_series(
                    g.passing
                        .iter()
                        .map(|&p| TriangleMarker::new(p, 5, c.filled())),
                )
                .map_err(err)?
                .label(format!("{}: ▲ passes every check, ● rejected", g.name))
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, c.filled()));
            if g.pareto.len() > 1 {
                chart
                    .draw_series(LineSeries::new(g.pareto.iter().copied(), c.stroke_width(1)))
                    .map_err(err)?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

/// An equal-mass histogram, 360 × 200 px: `quantiles` are 21 values at the 1st, 5.9th, …, 99th
/// percentiles (20 bins of mass 4.9 % each), drawn with height = density (mass / width) so a
/// bar's area is its share; `marks` are labelled vertical lines (e.g. P5, P50, P95).
pub fn histogram(title: &str, quantiles: &[f64; 21], marks: &[(&str, f64)]) -> String {
    const W: f64 = 360.0;
    const H: f64 = 180.0;
    const PAD: f64 = 30.0;
    let q = quantiles;
    let (lo, hi) = (q[0], q[20]);
    let span = (hi - lo).max(1e-12);
    let densities: Vec<f64> = q
        .windows(2)
        .map(|w| 0.049 / (w[1] - w[0]).max(span * 1e-6))
        .collect();
    let top = densities.iter().cloned().fold(0.0, f64::max).max(1e-300);
    let x = |v: f64| PAD + (v - lo) / span * (W - 2.0 * PAD);
    let mut svg = format!(
        r#"<svg class="histogram" xmlns="http://www.w3.org/2000/svg" width="{W}" height="{}" viewBox="0 0 {W} {}"><text x="{}" y="14" font-size="12" text-anchor="middle">{}</text>"#,
        H + 20.0,
        H + 20.0,
        W / 2.0,
        escape(title)
    );
    for (k, d) in densities.iter().enumerate() {
        let (x0, x1) = (x(q[k]), x(q[k + 1]));
        let h = d / top * (H - 2.0 * PAD);
        svg += &format!(
            r##"<rect x="{x0:.2}" y="{:.2}" width="{:.2}" height="{h:.2}" fill="#4a7fb5" stroke="#fff" stroke-width="0.5"/>"##,
            H - PAD - h,
            (x1 - x0).max(0.5)
        );
    }
    for (label, v) in marks {
        svg += &format!(
            r##"<line x1="{0:.2}" x2="{0:.2}" y1="{1}" y2="{2}" stroke="#c0392b"/><text x="{0:.2}" y="{3}" font-size="10" text-anchor="middle">{4} {v:.0}</text>"##,
            x(*v),
            PAD,
            H - PAD,
            PAD - 4.0,
            escape(label)
        );
    }
    let (right, axis, labels) = (W - PAD, H - PAD, H - PAD + 14.0);
    svg += &format!(
        r#"<line x1="{PAD}" x2="{right}" y1="{axis}" y2="{axis}" stroke="black"/><text x="{PAD}" y="{labels}" font-size="10">{lo:.0}</text><text x="{right}" y="{labels}" font-size="10" text-anchor="end">{hi:.0}</text></svg>"#
    );
    svg
}

/// One cell of a [`margin_grid`]: the smallest margin and the check it belongs to.
pub struct MarginCell {
    /// The smallest margin (fraction; < 0: a check fails), which sets the fill.
    pub margin: f64,
    /// Name of the check with that margin.
    pub binding_check: String,
}

/// Fill of a margin: red where a check fails (< 0), amber within 10 % of a limit, green beyond.
pub fn margin_color(margin: f64) -> &'static str {
    if margin.is_nan() || margin < 0.0 {
        "#e6735c"
    } else if margin < 0.1 {
        "#f5c56b"
    } else {
        "#7dcea0"
    }
}

/// A grid of margins, rows × columns (e.g. joints × wearers): each cell coloured by its smallest
/// margin ([`margin_color`]) and labelled with that margin and the check that binds; `None`
/// cells are grey ("—"). Hand-written SVG; every text escaped.
pub fn margin_grid(
    title: &str,
    columns: &[String],
    rows: &[String],
    cells: &[Vec<Option<MarginCell>>],
) -> String {
    const LEFT: f64 = 70.0;
    const TOP: f64 = 58.0;
    const CW: f64 = 150.0;
    const CH: f64 = 44.0;
    let w = LEFT + CW * columns.len() as f64 + 10.0;
    let h = TOP + CH * rows.len() as f64 + 30.0;
    let mut svg = format!(
        r#"<svg class="margin-grid" xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif"><text x="{}" y="16" font-size="13" text-anchor="middle">{}</text>"#,
        w / 2.0,
        escape(title)
    );
    for (c, name) in columns.iter().enumerate() {
        let x = LEFT + CW * (c as f64 + 0.5);
        svg += &format!(
            r#"<text x="{x:.1}" y="{:.1}" font-size="10" text-anchor="middle">{}</text>"#,
            TOP - 8.0,
            escape(name)
        );
    }
    for (r, name) in rows.iter().enumerate() {
        let y = TOP + CH * r as f64;
        svg += &format!(
            r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + CH / 2.0 + 4.0,
            escape(name)
        );
        for c in 0..columns.len() {
            let x = LEFT + CW * c as f64;
            let cell = cells
                .get(r)
                .and_then(|row| row.get(c))
                .and_then(|x| x.as_ref());
            let (fill, line1, line2) = match cell {
                Some(m) => (
                    margin_color(m.margin),
                    if m.margin.is_finite() {
                        format!("{:+.3}", m.margin)
                    } else {
                        "—".to_string()
                    },
                    escape(&m.binding_check),
                ),
                None => ("#dddddd", "—".to_string(), String::new()),
            };
            svg += &format!(
                r##"<rect class="cell" x="{x:.1}" y="{y:.1}" width="{CW}" height="{CH}" fill="{fill}" stroke="#ffffff" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{line1}</text><text x="{:.1}" y="{:.1}" font-size="9" text-anchor="middle">{line2}</text>"##,
                x + CW / 2.0,
                y + 18.0,
                x + CW / 2.0,
                y + 33.0
            );
        }
    }
    svg += &format!(
        r#"<text x="{LEFT}" y="{:.1}" font-size="10">smallest margin and the check that binds; red: fails (&lt; 0), amber: within 10 % of a limit, green: beyond</text></svg>"#,
        h - 10.0
    );
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_margin_grid_has_one_cell_per_row_and_column_coloured_by_margin() {
        let cell = |m: f64, c: &str| {
            Some(MarginCell {
                margin: m,
                binding_check: c.into(),
            })
        };
        let svg = margin_grid(
            "sizes <b>",
            &["P5".into(), "P95 & up".into()],
            &["hip".into(), "knee".into()],
            &[
                vec![cell(0.2, "motor-rms-torque"), cell(-0.3, "<x>")],
                vec![cell(0.05, "torque-speed-envelope"), None],
            ],
        );
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
        assert_eq!(svg.matches("class=\"cell\"").count(), 4);
        for (fill, n) in [
            ("#7dcea0", 1),
            ("#e6735c", 1),
            ("#f5c56b", 1),
            ("#dddddd", 1),
        ] {
            assert_eq!(
                svg.matches(&format!("fill=\"{fill}\"")).count(),
                n,
                "{fill}"
            );
        }
        assert!(svg.contains("+0.200") && svg.contains("-0.300"));
        assert!(!svg.contains("<b>") && !svg.contains("<x>") && svg.contains("P95 &amp; up"));
        assert_eq!(
            margin_color(f64::NAN),
            "#e6735c",
            "an unknown margin is not a pass"
        );
    }

    #[test]
    fn a_line_chart_escapes_its_labels_and_draws_every_series() {
        let s = [
            Series {
                label: "<b>one</b>".into(),
                points: vec![(0.0, 1.0), (1.0, 2.0)],
                color: &COLORS[0],
            },
            Series {
                label: "two".into(),
                points: vec![(0.0, -1.0), (1.0, f64::NAN)],
                color: &COLORS[1],
            },
        ];
        let svg = lines("t <x>", "x (s)", "y (N·m)", &s, false).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(!svg.contains("<b>"), "labels are escaped");
        assert!(svg.contains("&lt;b&gt;one"));
        // Each series: its line and its legend mark, in its colour (the NaN point skipped).
        for color in ["#1F77B4", "#D62728"] {
            assert_eq!(
                svg.matches(&format!("stroke=\"{color}\"")).count(),
                2,
                "{color}"
            );
        }
    }

    #[test]
    fn a_histogram_bar_area_is_its_share() {
        // Uniform 0..20 in equal-mass bins: every bar the same height.
        let q: [f64; 21] = std::array::from_fn(|k| k as f64);
        let svg = histogram("<t>", &q, &[("P50", 10.0)]);
        assert!(svg.contains("&lt;t&gt;"));
        let heights: Vec<&str> = svg
            .split("<rect")
            .skip(1)
            .map(|r| {
                r.split(" height=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
            })
            .collect();
        assert_eq!(heights.len(), 20);
        assert!(heights.iter().all(|h| *h == heights[0]), "{heights:?}");
    }
}
