//! A small element tree over quick-xml events for SSP files: namespace prefixes are dropped
//! (tools write `ssd:`, `ssc:`, `ssv:` or their own), and every element keeps its line for
//! error messages.

use quick_xml::events::Event;

#[derive(Debug, Clone)]
pub struct Element {
    /// Local name, without the namespace prefix.
    pub name: String,
    /// (local name, unescaped value); namespace declarations are left out.
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Element {
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }

    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

fn local(name: &[u8]) -> String {
    let name = String::from_utf8_lossy(name);
    name.rsplit(':').next().unwrap_or_default().to_string()
}

fn line_at(text: &str, position: usize) -> usize {
    // The event starts at the next '<' from where the previous one ended.
    let start = text[position.min(text.len())..].find('<').map_or(position, |i| position + i);
    text[..start.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}

fn element(text: &str, position: usize, start: &quick_xml::events::BytesStart) -> Result<Element, String> {
    let mut attributes = Vec::new();
    for attribute in start.attributes() {
        let attribute = attribute.map_err(|e| format!("line {}: bad attribute: {e}", line_at(text, position)))?;
        let key = String::from_utf8_lossy(attribute.key.as_ref()).to_string();
        if key == "xmlns" || key.starts_with("xmlns:") {
            continue;
        }
        let value = attribute
            .unescape_value()
            .map_err(|e| format!("line {}: bad attribute value: {e}", line_at(text, position)))?
            .into_owned();
        attributes.push((local(key.as_bytes()), value));
    }
    Ok(Element { name: local(start.name().as_ref()), attributes, children: Vec::new(), line: line_at(text, position) })
}

/// Parse a whole document into its root element. Errors carry the line.
pub fn parse(text: &str) -> Result<Element, String> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut stack: Vec<Element> = Vec::new();
    loop {
        let position = reader.buffer_position() as usize;
        let event = reader
            .read_event()
            .map_err(|e| format!("line {}: not well-formed XML: {e}", line_at(text, position)))?;
        match event {
            Event::Start(start) => stack.push(element(text, position, &start)?),
            Event::Empty(start) => {
                let e = element(text, position, &start)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None => return Ok(e),
                }
            }
            Event::End(_) => {
                let e = stack.pop().ok_or_else(|| format!("line {}: unexpected end tag", line_at(text, position)))?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None => return Ok(e),
                }
            }
            Event::Eof => {
                return Err(match stack.last() {
                    Some(open) => format!("line {}: element <{}> is not closed", open.line, open.name),
                    None => "the document is empty".into(),
                })
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_are_dropped_and_lines_kept() {
        let doc = "<?xml version=\"1.0\"?>\n<ssd:A xmlns:ssd=\"x\" name=\"n\">\n  <ssc:B v=\"1 &amp; 2\"/>\n  <C>\n  </C>\n</ssd:A>";
        let root = parse(doc).unwrap();
        assert_eq!((root.name.as_str(), root.line, root.attribute("name")), ("A", 2, Some("n")));
        assert_eq!(root.attributes.len(), 1);
        let b = root.child("B").unwrap();
        assert_eq!((b.line, b.attribute("v")), (3, Some("1 & 2")));
        assert_eq!(root.child("C").unwrap().line, 4);
    }

    #[test]
    fn malformed_documents_name_the_line() {
        let err = parse("<a>\n<b>\n</a>").unwrap_err();
        assert!(err.contains("line 3"), "{err}");
        assert!(parse("<a>\n<b x=1/></a>").unwrap_err().contains("line 2"));
        assert!(parse("<a>\n<b>").unwrap_err().contains("not closed"));
    }
}
