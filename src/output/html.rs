//! Self-contained HTML pages of the reports (`validate --report`, `ride --report`, `compare --plot`): one
//! file with its CSS and its plots inline (SVG), no scripts, links only to files written beside it, so it
//! opens in any browser from the folder it is in.

use std::fmt::Write as _;

use crate::model::csv_rows::CsvRows;

/// `s` with the characters HTML gives a meaning escaped.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// An element id from any text: letters, digits, `-` and `_` kept, the rest `-`.
pub fn anchor(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// How a table cell is marked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// Plain.
    Plain,
    /// A failure (red).
    Bad,
    /// A pass (green).
    Good,
    /// Not applicable or informational (grey).
    Quiet,
}

/// One table cell: its HTML (already escaped) and its mark.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The cell's HTML.
    pub html: String,
    /// Its mark.
    pub mark: Mark,
}

impl Cell {
    /// A cell of plain text (escaped).
    pub fn text(s: &str) -> Cell {
        Cell {
            html: escape(s),
            mark: Mark::Plain,
        }
    }

    /// A cell of HTML written by the caller.
    pub fn html(html: String) -> Cell {
        Cell {
            html,
            mark: Mark::Plain,
        }
    }

    /// The same cell, marked.
    pub fn marked(mut self, mark: Mark) -> Cell {
        self.mark = mark;
        self
    }
}

const STYLE: &str =
    "body{font-family:sans-serif;margin:1.5em auto;max-width:1300px;color:#222;padding:0 1em}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}\
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}\
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}\
th{background:#f0f0f0}td.bad{background:#fde2e2;color:#9b1c1c;font-weight:bold}\
td.good{color:#1e6b2e}td.quiet{color:#777}.summary{font-size:1.1em;padding:.6em .8em;\
border-left:5px solid #888;background:#f7f7f7}.summary.bad{border-color:#c62828}\
.summary.good{border-color:#2e7d32}figure{margin:.8em 0}figure svg{max-width:100%;height:auto}\
nav a{margin-right:1em}.failure{border:1px solid #e0b4b4;padding:.4em 1em;margin:1em 0;\
background:#fffafa}code{background:#f3f3f3;padding:0 .2em}";

/// An HTML page built section by section.
pub struct Page {
    title: String,
    body: String,
}

impl Page {
    /// An empty page titled `title`.
    pub fn new(title: &str) -> Page {
        Page {
            title: title.to_string(),
            body: String::new(),
        }
    }

    /// Raw HTML, written by the caller (escaped where it holds text).
    pub fn raw(&mut self, html: &str) -> &mut Page {
        self.body.push_str(html);
        self.body.push('\n');
        self
    }

    /// A heading of `level` (1–4) with the id `id` (for links), text escaped.
    pub fn heading(&mut self, level: u8, id: &str, text: &str) -> &mut Page {
        let level = level.clamp(1, 4);
        let _ = writeln!(
            self.body,
            "<h{level} id=\"{}\">{}</h{level}>",
            escape(id),
            escape(text)
        );
        self
    }

    /// A paragraph of text (escaped).
    pub fn paragraph(&mut self, text: &str) -> &mut Page {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
        self
    }

    /// A table: a header row and rows of cells.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<Cell>]) -> &mut Page {
        self.body.push_str("<table>\n<tr>");
        for h in header {
            let _ = write!(self.body, "<th>{}</th>", escape(h));
        }
        self.body.push_str("</tr>\n");
        for row in rows {
            self.body.push_str("<tr>");
            for c in row {
                let class = match c.mark {
                    Mark::Plain => "",
                    Mark::Bad => " class=\"bad\"",
                    Mark::Good => " class=\"good\"",
                    Mark::Quiet => " class=\"quiet\"",
                };
                let _ = write!(self.body, "<td{class}>{}</td>", c.html);
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
        self
    }

    /// A figure: an SVG document inline (its XML declaration dropped), with a caption (escaped).
    pub fn svg(&mut self, svg: &str, caption: &str) -> &mut Page {
        let start = svg.find("<svg").unwrap_or(0);
        let _ = writeln!(
            self.body,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            &svg[start..],
            escape(caption)
        );
        self
    }

    /// The whole document.
    pub fn finish(&self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{}</body>\n</html>\n",
            escape(&self.title),
            self.body
        )
    }
}

/// A link to `href` (a file beside the page or `#id`) with text `text`, escaped.
pub fn link(href: &str, text: &str) -> String {
    format!("<a href=\"{}\">{}</a>", escape(href), escape(text))
}

/// A table of CSV text (as seatdyn writes it, read back by the csv crate): its first line is the header.
pub fn csv_table(page: &mut Page, csv: &str) {
    let (header, rows) = match CsvRows::new(csv.as_bytes(), 1 << 16) {
        Ok(Some(mut table)) => {
            let mut rows: Vec<Vec<Cell>> = Vec::new();
            while let Ok(Some(row)) = table.next() {
                rows.push(row.cells().map(Cell::text).collect());
            }
            (table.columns().to_vec(), rows)
        }
        _ => (Vec::new(), Vec::new()),
    };
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    page.table(&header, &rows);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_csv_quotes_are_read() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let mut p = Page::new("t");
        csv_table(&mut p, "h1,h2,h3,h4\na,\"b, c\",\"d\"\"e\",\n");
        let html = p.finish();
        assert!(html.contains("<th>h4</th>"), "{html}");
        assert!(html.contains("b, c") && html.contains("d&quot;e"), "{html}");
        assert_eq!(anchor("curve:fg 1"), "curve-fg-1");
        let mut p = Page::new("t<");
        p.heading(2, "x", "A & B")
            .svg("<?xml version=\"1.0\"?><svg></svg>", "cap");
        let html = p.finish();
        assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<title>t&lt;</title>"));
        assert!(html.contains("<h2 id=\"x\">A &amp; B</h2>") && !html.contains("<?xml"));
    }
}
