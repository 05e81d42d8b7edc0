//! A small element tree over `xml-rs` (the XML reader RustDDS's own permissions parser sits on),
//! enough for SROS2 policies, DDS governance and permissions documents: elements, attributes
//! and text, no mixed content. Writing is plain text with escaping.

use xml::reader::{EventReader, ParserConfig, XmlEvent};

/// One element: local name, attributes (local names), child elements and its text.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Element {
    /// Local name (no namespace prefix).
    pub name: String,
    /// Attributes by local name, in document order.
    pub attrs: Vec<(String, String)>,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// Text content (trimmed, concatenated).
    pub text: String,
}

impl Element {
    /// Parses a document and returns its root element.
    pub fn parse(text: &str) -> Result<Element, String> {
        let config = ParserConfig::new()
            .trim_whitespace(true)
            .ignore_comments(true)
            .cdata_to_characters(true);
        let mut stack: Vec<Element> = Vec::new();
        let mut root = None;
        for ev in EventReader::new_with_config(text.as_bytes(), config) {
            match ev.map_err(|e| format!("XML: {e}"))? {
                XmlEvent::StartElement {
                    name, attributes, ..
                } => stack.push(Element {
                    name: name.local_name,
                    attrs: attributes
                        .into_iter()
                        .map(|a| (a.name.local_name, a.value))
                        .collect(),
                    ..Element::default()
                }),
                XmlEvent::Characters(t) => {
                    if let Some(e) = stack.last_mut() {
                        e.text.push_str(t.trim());
                    }
                }
                XmlEvent::EndElement { .. } => {
                    let done = stack.pop().ok_or("XML: unbalanced end tag")?;
                    match stack.last_mut() {
                        Some(parent) => parent.children.push(done),
                        None => root = Some(done),
                    }
                }
                _ => {}
            }
        }
        root.ok_or_else(|| "XML: no root element".to_string())
    }

    /// The value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Child elements named `name`.
    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// The first child element named `name`.
    pub fn first(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }
}

/// Escapes text for element content or a double-quoted attribute.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_elements_attributes_and_text() {
        let e = Element::parse(
            r#"<?xml version="1.0"?><a x="1"><!-- c --><b> t </b><b>u &amp; v</b></a>"#,
        )
        .unwrap();
        assert_eq!(e.name, "a");
        assert_eq!(e.attr("x"), Some("1"));
        let b: Vec<_> = e.all("b").map(|b| b.text.as_str()).collect();
        assert_eq!(b, ["t", "u & v"]);
        assert!(Element::parse("<a><b></a>").is_err());
        assert_eq!(escape("a<&>\""), "a&lt;&amp;&gt;&quot;");
    }
}
