//! Splitting a published data file into numbered, trimmed lines, and reading numbers from them.
//!
//! The files are bytes, not text: the free text after an end mark is often Latin-1, and a
//! DOS editor may have ended the file with 0x1A. So nothing here assumes UTF-8.

/// The DOS end-of-file byte: what follows it is not part of the file.
const DOS_EOF: u8 = 0x1a;

/// One line, without its terminator and surrounding blanks.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Line<'a> {
    /// 1-based, as an editor counts.
    pub no: usize,
    pub text: &'a [u8],
}

impl Line<'_> {
    pub fn is_blank(&self) -> bool {
        self.text.is_empty()
    }

    /// Whitespace-separated tokens.
    pub fn tokens(&self) -> impl Iterator<Item = &[u8]> {
        self.text
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty())
    }

    /// The line as it will appear in a message.
    pub fn found(&self) -> String {
        if self.is_blank() {
            "an empty line".to_string()
        } else {
            quote(self.text)
        }
    }
}

/// The lines of a file, and the number of its last line that is not blank: an error about
/// the end of the file ("ends without the end mark") points there, where the text stops.
#[derive(Debug)]
pub(crate) struct Lines<'a> {
    pub lines: Vec<Line<'a>>,
    pub last: usize,
}

/// Splits at `\n`, `\r\n` or a lone `\r`, after dropping a UTF-8 byte order mark and
/// everything from a DOS end-of-file byte on.
pub(crate) fn split(data: &[u8]) -> Lines<'_> {
    let data = data.strip_prefix(b"\xef\xbb\xbf").unwrap_or(data);
    let data = match data.iter().position(|&b| b == DOS_EOF) {
        Some(end) => &data[..end],
        None => data,
    };
    let mut lines = Vec::new();
    let mut start = 0;
    let mut i = 0;
    while i < data.len() {
        match data[i] {
            b'\n' => {
                lines.push(&data[start..i]);
                i += 1;
                start = i;
            }
            b'\r' => {
                lines.push(&data[start..i]);
                i += if data.get(i + 1) == Some(&b'\n') {
                    2
                } else {
                    1
                };
                start = i;
            }
            _ => i += 1,
        }
    }
    if start < data.len() {
        lines.push(&data[start..]);
    }
    let lines: Vec<Line> = lines
        .into_iter()
        .enumerate()
        .map(|(i, text)| Line {
            no: i + 1,
            text: text.trim_ascii(),
        })
        .collect();
    let last = lines
        .iter()
        .rev()
        .find(|l| !l.is_blank())
        .map_or(1, |l| l.no);
    Lines { lines, last }
}

/// Bytes shown in a message: lossy UTF-8, control characters escaped, long text cut.
pub(crate) fn quote(text: &[u8]) -> String {
    const MAX_CHARS: usize = 40;
    let lossy = String::from_utf8_lossy(text);
    let mut s = String::from("`");
    for (i, c) in lossy.chars().enumerate() {
        if i == MAX_CHARS {
            s.push('…');
            break;
        }
        if c.is_control() {
            s.extend(c.escape_default());
        } else {
            s.push(c);
        }
    }
    s.push('`');
    s
}

/// Why a token is not a whole number the importer accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum NumberError {
    NotANumber,
    Negative,
    TooLarge,
}

/// The largest number accepted anywhere: far above any real task time or count, and small
/// enough that a sum over a million tasks stays exact in an `f64`.
pub(crate) const MAX_NUMBER: u64 = 1_000_000_000;

/// A non-negative whole number, at most [`MAX_NUMBER`].
pub(crate) fn uint(token: &[u8]) -> Result<u64, NumberError> {
    let digits = match token.strip_prefix(b"+") {
        Some(rest) => rest,
        None => token,
    };
    if let Some(rest) = token.strip_prefix(b"-") {
        if !rest.is_empty() && rest.iter().all(u8::is_ascii_digit) {
            return Err(NumberError::Negative);
        }
        return Err(NumberError::NotANumber);
    }
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return Err(NumberError::NotANumber);
    }
    let mut v: u64 = 0;
    for &d in digits {
        v = v
            .checked_mul(10)
            .and_then(|v| v.checked_add(u64::from(d - b'0')))
            .ok_or(NumberError::TooLarge)?;
        if v > MAX_NUMBER {
            return Err(NumberError::TooLarge);
        }
    }
    Ok(v)
}

/// What a message says was found instead of an acceptable number.
pub(crate) fn number_found(token: &[u8], e: NumberError) -> String {
    match e {
        NumberError::NotANumber => quote(token),
        NumberError::Negative => format!("the negative number {}", quote(token)),
        NumberError::TooLarge => format!(
            "{}, which is larger than the {MAX_NUMBER} the importer accepts",
            quote(token)
        ),
    }
}

/// A pair `i,j` (blanks allowed around the comma), each a signed whole number.
///
/// Signed, because the SALBP end mark is `-1,-1`; range checks are the caller's.
pub(crate) fn pair(text: &[u8]) -> Option<(i64, i64)> {
    let comma = text.iter().position(|&b| b == b',')?;
    let a = signed(text[..comma].trim_ascii())?;
    let b = signed(text[comma + 1..].trim_ascii())?;
    Some((a, b))
}

/// A signed whole number of at most 18 digits (so it fits an `i64`), else `None`.
pub(crate) fn signed(token: &[u8]) -> Option<i64> {
    let (neg, digits) = match token.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, token),
    };
    if digits.is_empty() || digits.len() > 18 || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let v = digits
        .iter()
        .fold(0i64, |v, &d| v * 10 + i64::from(d - b'0'));
    Some(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_endings_bom_and_dos_eof() {
        let l = split(b"\xef\xbb\xbfa\r\nb\rc\n\n d \x1aignored\nmore");
        let texts: Vec<&[u8]> = l.lines.iter().map(|l| l.text).collect();
        assert_eq!(texts, vec![&b"a"[..], b"b", b"c", b"", b"d"]);
        assert_eq!(l.lines[4].no, 5);
        assert_eq!(l.last, 5);
        assert_eq!(split(b"a\n\nb\n\n\n").last, 3);
        assert_eq!(split(b"").last, 1);
    }

    #[test]
    fn numbers() {
        assert_eq!(uint(b"42"), Ok(42));
        assert_eq!(uint(b"+7"), Ok(7));
        assert_eq!(uint(b"-3"), Err(NumberError::Negative));
        assert_eq!(uint(b"-"), Err(NumberError::NotANumber));
        assert_eq!(uint(b"1.5"), Err(NumberError::NotANumber));
        assert_eq!(uint(b"99999999999999999999999"), Err(NumberError::TooLarge));
        assert_eq!(uint(b"1000000001"), Err(NumberError::TooLarge));
        assert_eq!(pair(b"3, 4"), Some((3, 4)));
        assert_eq!(pair(b"-1,-1"), Some((-1, -1)));
        assert_eq!(pair(b"3 4"), None);
        assert_eq!(pair(b"1234567890123456789,1"), None);
    }

    #[test]
    fn quoting_is_short_and_printable() {
        assert_eq!(quote(b"a\tb"), "`a\\tb`");
        assert_eq!(quote(&[b'x'; 50]).chars().count(), 43);
        assert_eq!(quote(b"\xe4"), "`\u{fffd}`");
    }
}
