//! What a user reads when a file is malformed: the exact message, with its line number,
//! for each kind of mistake, and what published quirks are accepted.

use flexteam_import::{Format, parse};

/// The message for `src`, or a panic naming the input if it was accepted.
fn error(format: Format, src: &[u8]) -> String {
    match parse(format, src) {
        Ok(g) => panic!(
            "accepted {:?}: {g:?}",
            String::from_utf8_lossy(src).into_owned()
        ),
        Err(e) => e.to_string(),
    }
}

#[test]
fn salbp_messages() {
    let cases: &[(&[u8], &str)] = &[
        (
            b"",
            "SALBP .IN2 line 1: the file ends without the task count on its first line",
        ),
        (
            b"seven\r\n1\r\n",
            "SALBP .IN2 line 1: expected the number of tasks (a whole number on the first line), found `seven`",
        ),
        (
            b"0\r\n-1,-1\r\n",
            "SALBP .IN2 line 1: expected at least one task, found a task count of 0",
        ),
        (
            b"3\r\n1\r\n2\r\n\r\n",
            "SALBP .IN2 line 3: the file ends without the time of task 3 of 3",
        ),
        (
            b"3\r\n1\r\n2.5\r\n3\r\n-1,-1\r\n",
            "SALBP .IN2 line 3: expected the time of task 2 of 3 (a whole number on a line of its own), found `2.5`",
        ),
        (
            b"2\r\n1\r\n-5\r\n-1,-1\r\n",
            "SALBP .IN2 line 3: expected the time of task 2 of 2 (a whole number on a line of its own), found the negative number `-5`",
        ),
        (
            b"99999999999999999999999\r\n",
            "SALBP .IN2 line 1: 99999999999999999999999 tasks is more than the 100000 tasks the importer accepts; is this the right file?",
        ),
        (
            b"2000000\r\n",
            "SALBP .IN2 line 1: 2000000 tasks is more than the 100000 tasks the importer accepts; is this the right file?",
        ),
        (
            b"2\r\n1\r\n1\r\n1,3\r\n-1,-1\r\n",
            "SALBP .IN2 line 4: task 3 does not exist: the file has tasks 1 to 2",
        ),
        (
            b"2\r\n1\r\n1\r\n0,1\r\n-1,-1\r\n",
            "SALBP .IN2 line 4: task 0 does not exist: the file has tasks 1 to 2",
        ),
        (
            b"2\r\n1\r\n1\r\n-1,2\r\n-1,-1\r\n",
            "SALBP .IN2 line 4: expected task numbers from 1 to 2 (only the end mark is `-1,-1`), found `-1,2`",
        ),
        (
            b"2\r\n1\r\n1\r\n2,2\r\n-1,-1\r\n",
            "SALBP .IN2 line 4: task 2 is said to precede itself; a precedence relation needs two different tasks",
        ),
        (
            b"3\r\n1\r\n1\r\n1\r\n1,2\r\n2,3\r\n3,1\r\n-1,-1\r\n",
            "SALBP .IN2 line 7: this precedence relation closes a cycle (1 -> 2 -> 3 -> 1): no task on it could ever start",
        ),
        (
            b"2\r\n1\r\n1\r\n1 2\r\n-1,-1\r\n",
            "SALBP .IN2 line 4: expected a precedence relation `i,j` or the end mark `-1,-1`, found `1 2`",
        ),
        (
            b"2\r\n1\r\n1\r\n1,2\r\n\r\n\r\n",
            "SALBP .IN2 line 4: the file ends without the end mark `-1,-1` after the precedence relations",
        ),
        // A DOS end-of-file byte ends the file, wherever it is.
        (
            b"2\r\n1\r\n\x1a1\r\n1,2\r\n-1,-1\r\n",
            "SALBP .IN2 line 2: the file ends without the time of task 2 of 2",
        ),
        // Old Mac line ends count as lines too.
        (
            b"2\r1\rx\r-1,-1\r",
            "SALBP .IN2 line 3: expected the time of task 2 of 2 (a whole number on a line of its own), found `x`",
        ),
    ];
    for (src, want) in cases {
        assert_eq!(
            &error(Format::Salbp, src),
            want,
            "input {:?}",
            String::from_utf8_lossy(src)
        );
    }
}

#[test]
fn salbp_accepts_the_published_quirks() {
    // CRLF, a trailing blank line, German free text in Latin-1 after the end mark, a DOS EOF byte.
    let g = parse(
        Format::Salbp,
        b"3\r\n4\r\n5\r\n6\r\n1,2\r\n1, 3\r\n1,2\r\n-1,-1\r\n\r\nKleinbildkamera (L\xfctz)\r\n\x1a\x1a",
    )
    .expect("accepted");
    assert_eq!(g.times, vec![4, 5, 6]);
    // The repeated `1,2` is dropped; blanks around the comma are fine.
    assert_eq!(g.edges, vec![(0, 1), (0, 2)]);
    // LF only, no final newline, a byte order mark, blank lines between the parts.
    let g = parse(Format::Salbp, b"\xef\xbb\xbf2\n\n7\n8\n\n-1,-1").expect("accepted");
    assert_eq!(g.times, vec![7, 8]);
    assert!(g.edges.is_empty());
}

const ALB: &str = "<number of tasks>\r\n3\r\n\r\n<cycle time>\r\n1000\r\n\r\n<order strength>\r\n0,268\r\n\r\n<task times>\r\n1 142\r\n2 34\r\n3 140\r\n\r\n<precedence relations>\r\n1,2\r\n2,3\r\n\r\n<end>\r\n";

fn alb(from: &str, to: &str) -> String {
    assert!(ALB.contains(from), "{from:?} not in the sample");
    error(Format::Alb, ALB.replacen(from, to, 1).as_bytes())
}

#[test]
fn alb_messages() {
    assert_eq!(
        alb("<task times>", "<task time>"),
        "SALBP .alb line 10: expected one of the tags <number of tasks>, <cycle time>, <order strength>, <task times>, <precedence relations>, <end>, found `<task time>`"
    );
    assert_eq!(
        alb("<number of tasks>\r\n", "3 tasks\r\n<number of tasks>\r\n"),
        "SALBP .alb line 1: expected the first tag, `<number of tasks>`, found `3 tasks`"
    );
    // Regression: a count too large for a number named the importer's largest number
    // (10^9), not the limit on tasks that it broke.
    assert_eq!(
        alb("<number of tasks>\r\n3", "<number of tasks>\r\n5000000000"),
        "SALBP .alb line 2: 5000000000 tasks is more than the 100000 tasks the importer accepts; is this the right file?"
    );
    assert_eq!(
        alb("<number of tasks>\r\n3", "<number of tasks>\r\n100001"),
        "SALBP .alb line 2: 100001 tasks is more than the 100000 tasks the importer accepts; is this the right file?"
    );
    assert_eq!(
        alb("<end>", "<cycle time>\r\n5\r\n<end>"),
        "SALBP .alb line 19: `<cycle time>` is given again (first on line 4)"
    );
    assert_eq!(
        alb("2 34\r\n", ""),
        "SALBP .alb line 10: expected a time for every task from 1 to 3 in this block, found no time for task 2"
    );
    assert_eq!(
        alb("3 140\r\n", "3 140\r\n2 35\r\n"),
        "SALBP .alb line 14: the time of task 2 is given again (first on line 12)"
    );
    assert_eq!(
        alb("3 140\r\n", "4 140\r\n"),
        "SALBP .alb line 13: task 4 does not exist: the file has tasks 1 to 3"
    );
    assert_eq!(
        alb("2 34", "2 thirty"),
        "SALBP .alb line 12: expected a task time (a whole number), found `thirty`"
    );
    assert_eq!(
        alb("2 34", "2"),
        "SALBP .alb line 12: expected a task number and its time, such as `1 142`, found `2`"
    );
    assert_eq!(
        alb("1000\r\n", ""),
        "SALBP .alb line 6: expected the value of `<cycle time>` (tag on line 4), found `<order strength>`"
    );
    assert_eq!(
        alb("3\r\n\r\n<cycle", "3\r\n4\r\n<cycle"),
        "SALBP .alb line 3: expected the next tag (this block holds a single value), found `4`"
    );
    assert_eq!(
        alb("0,268", "0;268"),
        "SALBP .alb line 8: expected the order strength (a decimal number such as `0,268`), found `0;268`"
    );
    assert_eq!(
        alb("2,3\r\n", "2,3\r\n3,1\r\n"),
        "SALBP .alb line 18: this precedence relation closes a cycle (1 -> 2 -> 3 -> 1): no task on it could ever start"
    );
    assert_eq!(
        alb("2,3", "3,3"),
        "SALBP .alb line 17: task 3 is said to precede itself; a precedence relation needs two different tasks"
    );
    assert_eq!(
        alb("2,3", "2,-3"),
        "SALBP .alb line 17: task -3 does not exist: the file has tasks 1 to 3"
    );
    assert_eq!(
        alb("<end>\r\n", ""),
        "SALBP .alb line 17: the file ends without the end tag `<end>`"
    );
    assert_eq!(
        alb("<precedence relations>\r\n1,2\r\n2,3\r\n", ""),
        "SALBP .alb line 16: the file ends without the block `<precedence relations>`"
    );
    assert_eq!(
        alb("3\r\n\r\n<cycle", "0\r\n\r\n<cycle"),
        "SALBP .alb line 2: expected at least one task, found a task count of 0"
    );
}

#[test]
fn alb_accepts_the_published_quirks() {
    let src = format!("{ALB}\r\nfree text after the end\r\n<unknown tag>\r\n\x1a");
    let g = parse(Format::Alb, src.as_bytes()).expect("accepted");
    assert_eq!(g.times, vec![142, 34, 140]);
    assert_eq!(g.edges, vec![(0, 1), (1, 2)]);
    assert_eq!(g.cycle_time, Some(1000));
    // Blocks in another order, task times out of order.
    let src = "<task times>\n2 5\n1 4\n<precedence relations>\n<number of tasks>\n2\n<end>";
    let g = parse(Format::Alb, src.as_bytes()).expect("accepted");
    assert_eq!(g.times, vec![4, 5]);
    assert!(g.edges.is_empty());
}

/// Five jobs: the dummy source 1, real jobs 2 to 4, the dummy sink 5. Lines are numbered
/// in the comments of the tests below.
const SM: &str = "\
************************************************************************
jobs (incl. supersource/sink ):  5
horizon                       :  9
************************************************************************
PRECEDENCE RELATIONS:
jobnr.    #modes  #successors   successors
   1        1          2           2   3
   2        1          1           4
   3        1          1           5
   4        1          1           5
   5        1          0
************************************************************************
REQUESTS/DURATIONS:
jobnr. mode duration  R 1
------------------------------------------------------------------------
  1      1     0       0
  2      1     3       1
  3      1     4       2
  4      1     2       0
  5      1     0       0
************************************************************************
RESOURCEAVAILABILITIES:
  R 1
   4
************************************************************************
";

fn sm(from: &str, to: &str) -> String {
    assert!(SM.contains(from), "{from:?} not in the sample");
    error(Format::Psplib, SM.replacen(from, to, 1).as_bytes())
}

#[test]
fn psplib_messages() {
    assert_eq!(
        sm("jobs (incl. supersource/sink ):  5\n", ""),
        "PSPLIB .sm line 4: the file ends without the line `jobs (incl. supersource/sink ):  N` before `PRECEDENCE RELATIONS:`"
    );
    assert_eq!(
        sm("):  5", "):  five"),
        "PSPLIB .sm line 2: expected the number of jobs after `jobs (incl. supersource/sink ):`, found `five`"
    );
    assert_eq!(
        sm("):  5", "):  100003"),
        "PSPLIB .sm line 2: 100001 tasks is more than the 100000 tasks the importer accepts; is this the right file?"
    );
    assert_eq!(
        sm("):  5", "):  12345678901"),
        "PSPLIB .sm line 2: 12345678901 jobs is more than the 100000 tasks the importer accepts; is this the right file?"
    );
    assert_eq!(
        sm("):  5", "):  2"),
        "PSPLIB .sm line 2: expected at least 3 jobs (the dummy source, one real job and the dummy sink), found 2 jobs"
    );
    assert_eq!(
        sm(
            "   2        1          1           4",
            "   2        1          2           4"
        ),
        "PSPLIB .sm line 8: expected 2 successors of job 2, as its successor count says, found 1"
    );
    assert_eq!(
        sm(
            "   2        1          1           4",
            "   2        3          1           4"
        ),
        "PSPLIB .sm line 8: job 2 has 3 modes; only single-mode instances (`.sm`, every job in mode 1) can be imported"
    );
    assert_eq!(
        sm(
            "   2        1          1           4",
            "   2        1          1           6"
        ),
        "PSPLIB .sm line 8: task 6 does not exist: the file has tasks 1 to 5"
    );
    assert_eq!(
        sm(
            "   2        1          1           4",
            "   2        1          1           2"
        ),
        "PSPLIB .sm line 8: task 2 is said to precede itself; a precedence relation needs two different tasks"
    );
    assert_eq!(
        sm(
            "   2        1          1           4",
            "   2        1          1           1"
        ),
        "PSPLIB .sm line 8: expected successors other than job 1, the dummy source that precedes all jobs, found job 1"
    );
    assert_eq!(
        sm(
            "   5        1          0",
            "   5        1          1           4"
        ),
        "PSPLIB .sm line 11: expected no successors of job 5, the dummy sink, found 1"
    );
    assert_eq!(
        sm(
            "   4        1          1           5",
            "   4        1          1           2"
        ),
        "PSPLIB .sm line 10: this precedence relation closes a cycle (2 -> 4 -> 2): no task on it could ever start"
    );
    assert_eq!(
        sm("   3        1          1           5\n", ""),
        "PSPLIB .sm line 9: expected the row of job 3 (rows are in job order), found the row of job 4"
    );
    assert_eq!(
        sm(
            "   3        1          1           5",
            "   3        1          1           x"
        ),
        "PSPLIB .sm line 9: expected the precedence row of job 3 (whole numbers only), found `x`"
    );
    assert_eq!(
        sm("   5        1          0", "   5        1"),
        "PSPLIB .sm line 11: expected the precedence row of job 5: job number, modes, successor count, successors, found `5        1`"
    );
    assert_eq!(
        sm("jobnr.    #modes", "job    #modes"),
        "PSPLIB .sm line 6: expected the column header of the precedence table, starting `jobnr.`, found `job    #modes  #successors   successors`"
    );
    assert_eq!(
        sm("REQUESTS/DURATIONS:", "REQUESTS:"),
        "PSPLIB .sm line 13: expected the section `REQUESTS/DURATIONS:` after the precedence table, found `REQUESTS:`"
    );
    assert_eq!(
        sm("  1      1     0       0", "  1      1     7       0"),
        "PSPLIB .sm line 16: expected duration 0 for job 1, the dummy source, found duration 7"
    );
    assert_eq!(
        sm("  3      1     4       2", "  3      2     4       2"),
        "PSPLIB .sm line 18: job 3 is given in mode 2; only single-mode instances (`.sm`, every job in mode 1) can be imported"
    );
    assert_eq!(
        sm("  3      1     4       2", "  3      1    -4       2"),
        "PSPLIB .sm line 18: expected the duration row of job 3 (whole numbers only), found the negative number `-4`"
    );
    assert_eq!(
        sm("  R 1\n   4\n", "  R 1\n"),
        "PSPLIB .sm line 24: expected the resource availabilities (whole numbers only), found `****************************************…`"
    );
    let truncated = &SM[..SM.find("  4      1").expect("row")];
    assert_eq!(
        error(Format::Psplib, truncated.as_bytes()),
        "PSPLIB .sm line 18: the file ends without the duration row of job 4 of 5"
    );
    assert_eq!(
        error(Format::Psplib, b"7\r\n1\r\n-1,-1\r\n"),
        "PSPLIB .sm line 3: the file ends without the section `PRECEDENCE RELATIONS:`"
    );
}

#[test]
fn psplib_drops_the_dummies_and_their_edges() {
    let crlf = SM.replace('\n', "\r\n") + "free text\r\n\x1a";
    let g = parse(Format::Psplib, crlf.as_bytes()).expect("accepted");
    assert_eq!(g.numbers, vec![2, 3, 4]);
    assert_eq!(g.times, vec![3, 4, 2]);
    // 1 -> 2, 1 -> 3 (source), 3 -> 5, 4 -> 5 (sink) are gone; 2 -> 4 stays, nothing bridges.
    assert_eq!(g.edges, vec![(0, 2)]);
}
