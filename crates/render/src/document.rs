//! A document of blocks — headings, paragraphs, tables, figures — built once and printed both
//! as Markdown and as one self-contained HTML page, so that the two never disagree. Text may
//! hold `code` spans between backticks. The HTML is written with maud, which escapes every
//! text by default; only the figures' SVG, made by this crate's [`SvgCanvas`](crate::svg::SvgCanvas),
//! goes in unescaped. In Markdown tables a `|` in a cell is escaped.

use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::svg;

/// One block of a document.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// The title.
    Heading(String),
    /// A section's heading.
    Subheading(String),
    /// A paragraph.
    Para(String),
    /// A table: the column names and the rows of cells.
    Table {
        /// The column names.
        head: Vec<String>,
        /// The rows, each as many cells as `head`.
        rows: Vec<Vec<String>>,
    },
    /// The figure at this index of the document's figures.
    Figure(usize),
}

/// A table with the column names `head`.
pub fn table(head: &[&str], rows: Vec<Vec<String>>) -> Block {
    Block::Table {
        head: head.iter().map(|h| h.to_string()).collect(),
        rows,
    }
}

/// A figure of a document: its file under `figures/`, caption and SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureFile {
    /// The file's name under `figures/`.
    pub file: String,
    /// The caption, which may hold `code` spans.
    pub caption: String,
    /// The figure as SVG text.
    pub svg: String,
}

/// The document as Markdown; figures are linked from `figures/`.
pub fn markdown(blocks: &[Block], figures: &[FigureFile]) -> String {
    let mut md = String::new();
    for block in blocks {
        match block {
            Block::Heading(t) => md.push_str(&format!("# {t}\n\n")),
            Block::Subheading(t) => md.push_str(&format!("## {t}\n\n")),
            Block::Para(t) => md.push_str(&format!("{t}\n\n")),
            Block::Table { head, rows } => {
                md.push_str(&markdown_row(head));
                md.push_str(&markdown_row(&vec!["---".to_string(); head.len()]));
                for row in rows {
                    md.push_str(&markdown_row(row));
                }
                md.push('\n');
            }
            Block::Figure(i) => {
                let f = &figures[*i];
                md.push_str(&format!(
                    "![{}](figures/{})\n\n*{}*\n\n",
                    f.file, f.file, f.caption
                ));
            }
        }
    }
    md
}

/// One row of a Markdown table, a `|` inside a cell escaped.
fn markdown_row(cells: &[String]) -> String {
    let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
    format!("| {} |\n", cells.join(" | "))
}

/// The style of the HTML page.
const STYLE: &str = "body { font-family: sans-serif; max-width: 60em; margin: 2em auto; \
                     line-height: 1.4; }\n\
                     table { border-collapse: collapse; margin: 1em 0; }\n\
                     th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; }\n\
                     figure { margin: 1em 0; } figure svg { max-width: 100%; height: auto; }\n\
                     code { background: #f2f2f2; padding: 0 0.2em; }\n";

/// The document as one self-contained HTML page titled `title`, the figures inline.
pub fn html(title: &str, blocks: &[Block], figures: &[FigureFile]) -> String {
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { (title) }
                // a constant of this module
                style { (PreEscaped(STYLE)) }
            }
            body {
                @for block in blocks { (html_block(block, figures)) }
            }
        }
    };
    let mut text = page.into_string();
    text.push('\n');
    text
}

/// One block as HTML.
fn html_block(block: &Block, figures: &[FigureFile]) -> Markup {
    match block {
        Block::Heading(t) => html! { h1 { (inline(t)) } },
        Block::Subheading(t) => html! { h2 { (inline(t)) } },
        Block::Para(t) => html! { p { (inline(t)) } },
        Block::Table { head, rows } => html! {
            table {
                tr { @for c in head { th { (inline(c)) } } }
                @for row in rows { tr { @for c in row { td { (inline(c)) } } } }
            }
        },
        Block::Figure(i) => {
            let f = &figures[*i];
            html! {
                figure {
                    // SVG made by this crate's SvgCanvas, which escapes its own text
                    (PreEscaped(svg::inline(&f.svg)))
                    figcaption { (inline(&f.caption)) }
                }
            }
        }
    }
}

/// Text with `code` spans between backticks, escaped.
fn inline(text: &str) -> Markup {
    html! {
        @for (i, part) in text.split('`').enumerate() {
            @if i % 2 == 1 { code { (part) } } @else { (part) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> (Vec<Block>, Vec<FigureFile>) {
        let blocks = vec![
            Block::Heading("A <b> & `code`".into()),
            Block::Para("plain `x < y` text".into()),
            table(&["a", "b|c"], vec![vec!["1 | 2".into(), "`3`".into()]]),
            Block::Figure(0),
        ];
        let figures = vec![FigureFile {
            file: "f.svg".into(),
            caption: "the `f` figure".into(),
            svg: "<svg xmlns=\"http://www.w3.org/2000/svg\"><text>&lt;</text></svg>\n".into(),
        }];
        (blocks, figures)
    }

    #[test]
    fn markdown_prints_every_block_and_escapes_bars_in_cells() {
        let (blocks, figures) = doc();
        assert_eq!(
            markdown(&blocks, &figures),
            "# A <b> & `code`\n\n\
             plain `x < y` text\n\n\
             | a | b\\|c |\n| --- | --- |\n| 1 \\| 2 | `3` |\n\n\
             ![f.svg](figures/f.svg)\n\n*the `f` figure*\n\n"
        );
    }

    #[test]
    fn html_escapes_text_and_marks_code_spans() {
        let (blocks, figures) = doc();
        let page = html("t <1>", &blocks, &figures);
        assert!(
            page.starts_with("<!DOCTYPE html><html lang=\"en\">"),
            "{page}"
        );
        assert!(page.contains("<title>t &lt;1&gt;</title>"));
        assert!(page.contains("<h1>A &lt;b&gt; &amp; <code>code</code></h1>"));
        assert!(page.contains("<p>plain <code>x &lt; y</code> text</p>"));
        assert!(page.contains("<tr><th>a</th><th>b|c</th></tr>"));
        assert!(page.contains("<tr><td>1 | 2</td><td><code>3</code></td></tr>"));
        assert!(!page.contains("<b>"));
    }

    #[test]
    fn html_puts_figures_in_unescaped_without_their_namespace() {
        let (blocks, figures) = doc();
        let page = html("t", &blocks, &figures);
        assert!(page.contains(
            "<figure><svg><text>&lt;</text></svg>\n<figcaption>the <code>f</code> figure</figcaption></figure>"
        ));
        assert!(!page.contains("http"));
    }
}
