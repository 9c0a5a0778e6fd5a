//! Self-contained HTML reports: sections of text, inline SVG figures ([`svg`] charts,
//! [`mesh_view`] meshes) and tables, in one file with no network resources. A small inline
//! script counts the figures that rendered (non-empty SVG bounding boxes) and any script
//! errors into `<body data-figures=… data-rendered=… data-errors=…>`, which a headless
//! browser check reads back.

pub mod mesh_view;
pub mod svg;

use std::fmt::Write;
use svg::escape;

/// One figure: an SVG element and its caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub id: String,
    pub caption: String,
    pub svg: String,
}

/// A table: caption, header row, body rows (cells are text, escaped on output).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub caption: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// A section: paragraphs, then tables, then a row of figures.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Section {
    pub id: String,
    pub title: String,
    pub paragraphs: Vec<String>,
    pub tables: Vec<Table>,
    pub figures: Vec<Figure>,
}

/// A whole report.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Document {
    pub title: String,
    /// What did not converge or was left out: shown first, in a box that cannot be missed.
    pub warnings: Vec<String>,
    pub intro: Vec<String>,
    pub sections: Vec<Section>,
}

impl Document {
    /// Figures in the document.
    pub fn figure_count(&self) -> usize {
        self.sections.iter().map(|s| s.figures.len()).sum()
    }

    /// The document as one HTML5 page.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
             <title>{}</title><style>{STYLE}</style></head>\n<body data-figures=\"{}\">\n<h1>{}</h1>\n",
            escape(&self.title),
            self.figure_count(),
            escape(&self.title)
        );
        h.push_str("<nav><ol>");
        for s in &self.sections {
            let _ = write!(
                h,
                "<li><a href=\"#{}\">{}</a></li>",
                escape(&s.id),
                escape(&s.title)
            );
        }
        h.push_str("</ol></nav>\n");
        if !self.warnings.is_empty() {
            h.push_str(
                "<div class=\"warnings\" id=\"warnings\" role=\"alert\"><h2>Warnings</h2><ul>",
            );
            for w in &self.warnings {
                let _ = write!(h, "<li>{}</li>", escape(w));
            }
            h.push_str("</ul></div>\n");
        }
        for p in &self.intro {
            let _ = writeln!(h, "<p>{}</p>", escape(p));
        }
        for s in &self.sections {
            let _ = writeln!(
                h,
                "<section id=\"{}\"><h2>{}</h2>",
                escape(&s.id),
                escape(&s.title)
            );
            for p in &s.paragraphs {
                let _ = writeln!(h, "<p>{}</p>", escape(p));
            }
            for t in &s.tables {
                let _ = write!(h, "<table><caption>{}</caption><tr>", escape(&t.caption));
                for c in &t.header {
                    let _ = write!(h, "<th>{}</th>", escape(c));
                }
                h.push_str("</tr>");
                for r in &t.rows {
                    h.push_str("<tr>");
                    for c in r {
                        let _ = write!(h, "<td>{}</td>", escape(c));
                    }
                    h.push_str("</tr>");
                }
                h.push_str("</table>\n");
            }
            if !s.figures.is_empty() {
                h.push_str("<div class=\"figures\">");
                for f in &s.figures {
                    let _ = writeln!(
                        h,
                        "<figure id=\"{}\" class=\"plot\">{}<figcaption>{}</figcaption></figure>",
                        escape(&f.id),
                        f.svg,
                        escape(&f.caption)
                    );
                }
                h.push_str("</div>");
            }
            h.push_str("</section>\n");
        }
        let _ = write!(h, "<script>{SCRIPT}</script>\n</body></html>\n");
        h
    }
}

const STYLE: &str = ".warnings{border:3px solid #c00;background:#fee;padding:0 1em;margin:1em 0}\
body{font-family:sans-serif;max-width:1500px;margin:1em auto;padding:0 1em;\
color:#222}h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}\
.figures{display:flex;flex-wrap:wrap;gap:12px}figure{margin:0;border:1px solid #ddd;\
padding:4px;background:#fff}figcaption{font-size:.85em;max-width:460px;color:#444}\
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}caption{text-align:left;\
font-weight:bold;padding:.3em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}\
th{background:#f2f2f2}nav ol{columns:3}";

/// Counts rendered figures and script errors for the browser check (no network, no output
/// unless something is wrong).
const SCRIPT: &str = "(function(){var b=document.body,errors=0;\
window.addEventListener('error',function(){errors++;b.dataset.errors=errors;});\
var figs=document.querySelectorAll('figure.plot'),ok=0;\
figs.forEach(function(f){var s=f.querySelector('svg');if(!s)return;var r=s.getBBox();\
if(r.width>0&&r.height>0&&s.childElementCount>1)ok++;});\
b.dataset.rendered=ok;b.dataset.errors=errors;})();";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_document_lists_its_sections_and_escapes_text() {
        let d = Document {
            title: "R & D".into(),
            warnings: vec![],
            intro: vec!["a < b".into()],
            sections: vec![Section {
                id: "s1".into(),
                title: "One".into(),
                paragraphs: vec![],
                tables: vec![Table {
                    caption: "T".into(),
                    header: vec!["k".into(), "v".into()],
                    rows: vec![vec!["x".into(), "<1>".into()]],
                }],
                figures: vec![Figure {
                    id: "f1".into(),
                    caption: "c".into(),
                    svg: "<svg></svg>".into(),
                }],
            }],
        };
        let h = d.to_html();
        assert!(h.starts_with("<!DOCTYPE html>"));
        assert!(h.contains("<title>R &amp; D</title>") && h.contains("a &lt; b"));
        assert!(h.contains("<td>&lt;1&gt;</td>") && h.contains("href=\"#s1\""));
        assert!(h.contains("data-figures=\"1\"") && h.contains("<figure id=\"f1\""));
        assert!(!h.contains("class=\"warnings\""));
        let w = Document {
            warnings: vec!["DEM: no equilibrium".into()],
            ..d
        }
        .to_html();
        // The warnings come first, before the intro and the sections.
        let at = w.find("<li>DEM: no equilibrium</li>").unwrap();
        assert!(w.contains("role=\"alert\"") && at < w.find("a &lt; b").unwrap());
        // Nothing is fetched from anywhere.
        assert!(!h.contains(" src=") && !h.contains("href=\"http") && !h.contains("url("));
    }
}
