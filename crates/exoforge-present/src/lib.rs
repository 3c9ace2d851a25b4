//! Exoforge's presentation kit, shared by every front end that writes HTML (the CLI's reports
//! and the studio page): one escape function ([`escape`]), one SVG plot kit ([`plot`]) and the
//! design report ([`design_report`]). Strings in, strings out: no physics, no files.

#![forbid(unsafe_code)]

pub mod design_report;
pub mod plot;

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
