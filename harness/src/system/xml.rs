//! A small element tree over quick-xml events for SSP files. Read: namespace prefixes are
//! dropped (tools write `ssd:`, `ssc:`, `ssv:` or their own), and every element keeps its line
//! for error messages (found in one pass: line numbers cost O(n) for the whole file). Written:
//! names as given (with their prefix), attribute values escaped, two-space indentation.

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

    /// A new element to write; `name` carries its prefix (`ssd:Component`).
    pub fn new(name: &str) -> Element {
        Element { name: name.to_string(), attributes: Vec::new(), children: Vec::new(), line: 0 }
    }

    pub fn with(mut self, attribute: &str, value: impl ToString) -> Element {
        self.attributes.push((attribute.to_string(), value.to_string()));
        self
    }

    pub fn push(&mut self, child: Element) -> &mut Element {
        self.children.push(child);
        self.children.last_mut().unwrap_or_else(|| unreachable!("just pushed"))
    }

    pub fn containing(mut self, child: Element) -> Element {
        self.children.push(child);
        self
    }

    /// The document: an XML declaration and this element.
    pub fn to_document(&self) -> String {
        let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        self.write(&mut out, 0);
        out
    }

    fn write(&self, out: &mut String, depth: usize) {
        let indent = "  ".repeat(depth);
        out.push_str(&indent);
        out.push('<');
        out.push_str(&self.name);
        for (k, v) in &self.attributes {
            out.push_str(&format!(" {k}=\"{}\"", quick_xml::escape::escape(v.as_str())));
        }
        if self.children.is_empty() {
            out.push_str("/>\n");
            return;
        }
        out.push_str(">\n");
        for c in &self.children {
            c.write(out, depth + 1);
        }
        out.push_str(&format!("{indent}</{}>\n", self.name));
    }
}

fn local(name: &[u8]) -> String {
    let name = String::from_utf8_lossy(name);
    name.rsplit(':').next().unwrap_or_default().to_string()
}

/// Line numbers of positions that only grow: each byte is counted once over the whole file.
struct Lines<'a> {
    text: &'a [u8],
    counted: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, position: usize) -> usize {
        // The event starts at the next '<' from where the previous one ended.
        let from = position.min(self.text.len());
        let start = self.text[from..].iter().position(|b| *b == b'<').map_or(from, |i| from + i);
        if start > self.counted {
            self.line += self.text[self.counted..start].iter().filter(|b| **b == b'\n').count();
            self.counted = start;
        }
        self.line
    }
}

fn element(lines: &mut Lines, position: usize, start: &quick_xml::events::BytesStart) -> Result<Element, String> {
    let mut attributes = Vec::new();
    for attribute in start.attributes() {
        let attribute = attribute.map_err(|e| format!("line {}: bad attribute: {e}", lines.at(position)))?;
        let key = String::from_utf8_lossy(attribute.key.as_ref()).to_string();
        if key == "xmlns" || key.starts_with("xmlns:") {
            continue;
        }
        let value = attribute.unescape_value().map_err(|e| format!("line {}: bad attribute value: {e}", lines.at(position)))?.into_owned();
        attributes.push((local(key.as_bytes()), value));
    }
    Ok(Element { name: local(start.name().as_ref()), attributes, children: Vec::new(), line: lines.at(position) })
}

/// Parse a whole document into its root element. Errors carry the line.
pub fn parse(text: &str) -> Result<Element, String> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut lines = Lines { text: text.as_bytes(), counted: 0, line: 1 };
    let mut stack: Vec<Element> = Vec::new();
    loop {
        let position = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| format!("line {}: not well-formed XML: {e}", lines.at(position)))?;
        match event {
            Event::Start(start) => stack.push(element(&mut lines, position, &start)?),
            Event::Empty(start) => {
                let e = element(&mut lines, position, &start)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None => return Ok(e),
                }
            }
            Event::End(_) => {
                let e = stack.pop().ok_or_else(|| format!("line {}: unexpected end tag", lines.at(position)))?;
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

    #[test]
    fn written_documents_read_back_with_escaped_values() {
        let mut root = Element::new("ssd:A").with("name", "a \"b\" & <c>");
        root.push(Element::new("ssc:B").with("v", 1.5));
        let back = parse(&root.to_document()).unwrap();
        assert_eq!((back.name.as_str(), back.attribute("name")), ("A", Some("a \"b\" & <c>")));
        assert_eq!(back.child("B").unwrap().attribute("v"), Some("1.5"));
    }
}
