//! The virtual cell's trace on its way into the journal: each line once, in order, and the
//! lines a hub that was down never heard asked for again.
//!
//! The virtual cell numbers its lines (from 0) and publishes them again from a number on
//! request. A run that was killed and resumed missed what the cell wrote in between; a
//! line numbered past the next one expected shows the gap, and a resumed run asks at once.

use std::time::{Duration, Instant};

/// How long an unanswered request for the missing lines stands before it is made again.
const ASK_AGAIN_AFTER: Duration = Duration::from_millis(1000);

/// What to do with a trace line that came in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Take {
    /// The next line: append it.
    Append,
    /// A line the journal has already, or one after a gap already asked about.
    Skip,
    /// A line after a gap: skip it and ask the virtual cell for the lines from this number.
    Ask(u64),
}

#[derive(Debug)]
pub struct TraceFeed {
    next: u64,
    asked: Option<(u64, Instant)>,
    ended: bool,
}

impl TraceFeed {
    /// A feed into a journal that holds `have` lines of the run's trace already.
    pub fn new(have: u64) -> TraceFeed {
        TraceFeed {
            next: have,
            asked: None,
            ended: false,
        }
    }

    /// The number of the next line the journal needs.
    pub fn next(&self) -> u64 {
        self.next
    }

    /// Whether the trace's `end` line is in the journal: the virtual cell has stopped.
    pub fn ended(&self) -> bool {
        self.ended
    }

    /// What to do with `line`, numbered `n` (`None`: a virtual cell that numbers no lines,
    /// whose lines are taken as they come), at `now`.
    pub fn take(&mut self, n: Option<u64>, line: &str, now: Instant) -> Take {
        let append = |feed: &mut TraceFeed| {
            feed.next += 1;
            feed.ended |= line.contains("\"kind\":\"end\"");
            Take::Append
        };
        let Some(n) = n else {
            return append(self);
        };
        if n == self.next {
            return append(self);
        }
        if n < self.next {
            return Take::Skip;
        }
        let fresh = self.asked.is_none_or(|(from, at)| {
            from != self.next || now.duration_since(at) >= ASK_AGAIN_AFTER
        });
        if fresh {
            self.asked = Some((self.next, now));
            Take::Ask(self.next)
        } else {
            Take::Skip
        }
    }
}

/// A trace sample's line number, from its attachment.
pub fn line_number(attachment: Option<&[u8]>) -> Option<u64> {
    std::str::from_utf8(attachment?).ok()?.trim().parse().ok()
}

#[cfg(test)]
mod tests {
    use super::{ASK_AGAIN_AFTER, Take, TraceFeed, line_number};
    use std::time::Instant;

    #[test]
    fn lines_are_taken_once_in_order_and_a_gap_is_asked_for_once_a_second() {
        let t0 = Instant::now();
        let mut feed = TraceFeed::new(2);
        assert_eq!(feed.take(Some(1), "old", t0), Take::Skip);
        assert_eq!(feed.take(Some(2), "two", t0), Take::Append);
        // Lines 3 and 4 went missing while the hub was down.
        assert_eq!(feed.take(Some(5), "five", t0), Take::Ask(3));
        assert_eq!(feed.take(Some(6), "six", t0), Take::Skip);
        assert_eq!(
            feed.take(Some(7), "seven", t0 + ASK_AGAIN_AFTER),
            Take::Ask(3)
        );
        for (n, line) in [(3, "three"), (4, "four"), (5, "five")] {
            assert_eq!(feed.take(Some(n), line, t0), Take::Append);
        }
        assert_eq!(feed.next(), 6);
        assert!(!feed.ended());
        assert_eq!(
            feed.take(Some(6), r#"{"t":9.0,"kind":"end","completed":true}"#, t0),
            Take::Append
        );
        assert!(feed.ended());
    }

    #[test]
    fn unnumbered_lines_are_taken_as_they_come() {
        let mut feed = TraceFeed::new(0);
        assert_eq!(feed.take(None, "a", Instant::now()), Take::Append);
        assert_eq!(feed.take(None, "b", Instant::now()), Take::Append);
        assert_eq!(feed.next(), 2);
        assert_eq!(line_number(Some(b"17")), Some(17));
        assert_eq!(line_number(Some(b"x")), None);
        assert_eq!(line_number(None), None);
    }
}
