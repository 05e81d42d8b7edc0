//! A small YAML node tree with positions, built from `granit-parser` events.
//!
//! Built with an explicit stack (no recursion); the parser's nesting limits bound the depth.

use granit_parser::{Event, Options, Parser, ScalarStyle, Span, Tag};

/// 1-based line and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Pos {
    pub line: usize,
    pub col: usize,
}

impl Pos {
    fn of(span: &Span) -> Self {
        Pos {
            line: span.start.line(),
            col: span.start.col() + 1,
        }
    }
}

/// How a scalar was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Style {
    Plain,
    Quoted,
    Block,
}

/// The YAML core tag of a scalar that changes its typing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CoreTag {
    None,
    Str,
    Null,
}

#[derive(Debug)]
pub(crate) enum Node {
    Scalar {
        text: String,
        style: Style,
        tag: CoreTag,
        pos: Pos,
    },
    Seq {
        items: Vec<Node>,
        pos: Pos,
    },
    Map {
        entries: Vec<(Node, Node)>,
        pos: Pos,
    },
}

impl Node {
    pub(crate) fn pos(&self) -> Pos {
        match self {
            Node::Scalar { pos, .. } | Node::Seq { pos, .. } | Node::Map { pos, .. } => *pos,
        }
    }

    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Node::Scalar { .. } => "a scalar",
            Node::Seq { .. } => "a sequence",
            Node::Map { .. } => "a mapping",
        }
    }
}

/// A failure to build the tree: a YAML syntax error or an alias (rcl: "Will not support
/// aliasing").
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SyntaxError {
    pub pos: Pos,
    pub message: String,
}

enum Frame {
    Seq(Vec<Node>, Pos),
    Map(Vec<(Node, Node)>, Option<Node>, Pos),
}

fn core_tag(tag: Option<&Tag>) -> CoreTag {
    match tag.and_then(Tag::core_suffix) {
        Some("str") => CoreTag::Str,
        Some("null") => CoreTag::Null,
        _ => CoreTag::None,
    }
}

/// Parses every document of `text`; an empty document (or stream) yields no node.
pub(crate) fn parse_documents(text: &str) -> Result<Vec<Node>, SyntaxError> {
    let mut options = Options::default();
    options.emit_comments = false;
    options.flow_nesting_limit = 128;
    options.block_nesting_limit = 128;
    let parser = Parser::new_from_str_with_options(text, options);
    let mut docs = Vec::new();
    let mut stack: Vec<Frame> = Vec::new();
    for item in parser {
        let (event, span) = item.map_err(|e| SyntaxError {
            pos: Pos {
                line: e.marker().line(),
                col: e.marker().col() + 1,
            },
            message: e.kind().to_string(),
        })?;
        let pos = Pos::of(&span);
        let node = match event {
            Event::Scalar {
                value, style, tag, ..
            } => {
                let (style, omitted) = match style {
                    ScalarStyle::SingleQuoted { .. } | ScalarStyle::DoubleQuoted { .. } => {
                        (Style::Quoted, false)
                    }
                    ScalarStyle::Plain { implicit, .. } => (Style::Plain, implicit),
                    _ => (Style::Block, false),
                };
                Node::Scalar {
                    // The parser reports an omitted node (`key:`) as `~`; keep it empty.
                    text: if omitted {
                        String::new()
                    } else {
                        value.into_owned()
                    },
                    style,
                    tag: core_tag(tag.as_deref()),
                    pos,
                }
            }
            Event::SequenceStart { .. } => {
                stack.push(Frame::Seq(Vec::new(), pos));
                continue;
            }
            Event::MappingStart { .. } => {
                stack.push(Frame::Map(Vec::new(), None, pos));
                continue;
            }
            Event::SequenceEnd { .. } | Event::MappingEnd { .. } => match stack.pop() {
                Some(Frame::Seq(items, pos)) => Node::Seq { items, pos },
                Some(Frame::Map(entries, _, pos)) => Node::Map { entries, pos },
                None => continue,
            },
            Event::Alias { .. } | Event::UnresolvedAlias { .. } => {
                return Err(SyntaxError {
                    pos,
                    message: "YAML aliases are not supported (rcl rejects them too)".into(),
                });
            }
            _ => continue,
        };
        match stack.last_mut() {
            None => docs.push(node),
            Some(Frame::Seq(items, _)) => items.push(node),
            Some(Frame::Map(entries, pending, _)) => match pending.take() {
                None => *pending = Some(node),
                Some(key) => entries.push((key, node)),
            },
        }
    }
    // A document that is only an omitted (empty) scalar carries no content.
    docs.retain(|d| {
        !matches!(d, Node::Scalar { text, style: Style::Plain, tag: CoreTag::None, .. }
            if text.is_empty())
    });
    Ok(docs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_one_based() {
        let docs = parse_documents("a:\n  b: [1, 'x']\n").unwrap();
        let Node::Map { entries, pos } = &docs[0] else {
            panic!()
        };
        assert_eq!(*pos, Pos { line: 1, col: 1 });
        let Node::Map { entries: inner, .. } = &entries[0].1 else {
            panic!()
        };
        assert_eq!(inner[0].0.pos(), Pos { line: 2, col: 3 });
        let Node::Seq { items, .. } = &inner[0].1 else {
            panic!()
        };
        assert_eq!(items[1].pos(), Pos { line: 2, col: 10 });
        assert!(matches!(
            &items[1],
            Node::Scalar {
                style: Style::Quoted,
                ..
            }
        ));
    }

    #[test]
    fn empty_inputs_have_no_documents() {
        assert!(parse_documents("").unwrap().is_empty());
        assert!(parse_documents("# only a comment\n").unwrap().is_empty());
        assert!(parse_documents("---\n...\n").unwrap().is_empty());
    }

    #[test]
    fn aliases_and_syntax_errors() {
        let e = parse_documents("a: &x 1\nb: *x\n").unwrap_err();
        assert_eq!(e.pos.line, 2);
        let e = parse_documents("a: [1, 2\n").unwrap_err();
        assert!(e.pos.line >= 1, "{e:?}");
    }
}
