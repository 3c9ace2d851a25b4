//! Exoforge's presentation kit, shared by every front end that writes HTML (the CLI's reports
//! and the studio page): one escape function ([`escape`]), one SVG plot kit ([`plot`]) and the
//! design report ([`design_report`]). Strings in, strings out: no physics, no files.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod design_report;
pub mod plot;
pub mod table;
pub mod tables;

/// One self-contained HTML page around `body` (which is trusted markup; `title` is escaped):
/// the reports' one stylesheet, and a script that sets `data-plots` on the body to the number of
/// plotted figures (`figure.plot svg`), which the browser checks read.
pub fn page(title: &str, body: &str) -> String {
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; color: #222; }}
table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; }}
td, th {{ border: 1px solid #ccc; padding: 3px 8px; text-align: right; }}
th {{ background: #f0f0f0; }}
td:first-child, th:first-child {{ text-align: left; }}
pre {{ font-size: 11px; overflow-x: auto; }}
figure {{ margin: 1em 0; }}
.row {{ display: flex; flex-wrap: wrap; gap: 8px; }}
.err {{ color: #b00; }}
</style></head>
<body data-plots="0">
{body}
<script>
document.body.setAttribute("data-plots", String(document.querySelectorAll("figure.plot svg").length));
</script>
</body></html>
"#,
        title = escape(title)
    )
}

/// `text` safe inside HTML element content and inside single- or double-quoted attribute
/// values: `& < > " '` become character references.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escape_neutralises_markup_and_quotes() {
        assert_eq!(
            escape(r#"<script>alert('x&y')</script>" onload="#),
            "&lt;script&gt;alert(&#39;x&amp;y&#39;)&lt;/script&gt;&quot; onload="
        );
        assert_eq!(escape("N·m ≤ 5"), "N·m ≤ 5");
    }
}
