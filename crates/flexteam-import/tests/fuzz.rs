//! No parser panics, whatever the bytes: random input, mutations of real files, and
//! generated graphs with the mistakes the issue lists (0 tasks, out-of-range ids,
//! self-loops, duplicate edges, cycles, huge and negative numbers).
//!
//! Each case goes through [`flexteam_import::fuzz_all`], the cargo-fuzz target body: it
//! asserts that errors carry a line inside the input and that every accepted file becomes
//! a model `check` accepts without a diagnostic.

use flexteam_import::{Format, fuzz_all, parse};
use proptest::prelude::*;
use std::collections::BTreeSet;
use std::path::Path;

const IN2: &str = "7\r\n1\r\n5\r\n4\r\n3\r\n5\r\n6\r\n5\r\n1,2\r\n1,4\r\n2,3\r\n2,5\r\n4,7\r\n5,6\r\n-1,-1\r\n\r\n";
const ALB: &str = "<number of tasks>\r\n4\r\n\r\n<cycle time>\r\n1000\r\n\r\n<order strength>\r\n0,268\r\n\r\n<task times>\r\n1 142\r\n2 34\r\n3 140\r\n4 9\r\n\r\n<precedence relations>\r\n1,2\r\n2,3\r\n1,4\r\n\r\n<end>\r\n";
const SM: &str = "jobs (incl. supersource/sink ):  5\nPRECEDENCE RELATIONS:\njobnr.    #modes  #successors   successors\n   1        1          2           2   3\n   2        1          1           4\n   3        1          1           5\n   4        1          1           5\n   5        1          0\n****\nREQUESTS/DURATIONS:\njobnr. mode duration  R 1\n------\n  1      1     0       0\n  2      1     3       1\n  3      1     4       2\n  4      1     2       0\n  5      1     0       0\n****\nRESOURCEAVAILABILITIES:\n  R 1\n   4\n****\n";

/// The embedded samples, and the real files when `shared/benchmarks` is beside the checkout.
fn seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![
        IN2.as_bytes().to_vec(),
        ALB.as_bytes().to_vec(),
        SM.as_bytes().to_vec(),
    ];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks");
    for sub in ["salbp-scholl1993", "salbp-otto2013", "psplib-j30"] {
        if let Ok(entries) = std::fs::read_dir(dir.join(sub)) {
            let mut paths: Vec<_> = entries.flatten().map(|e| e.path()).collect();
            paths.sort();
            for p in paths {
                if matches!(
                    p.extension().and_then(|x| x.to_str()),
                    Some("IN2" | "alb" | "sm")
                ) && let Ok(bytes) = std::fs::read(&p)
                {
                    seeds.push(bytes);
                }
            }
        }
    }
    seeds
}

/// Lines worth inserting: end marks, tags, headings, and numbers at and past every limit.
const NASTY: &[&str] = &[
    "-1,-1",
    "0",
    "-7",
    "1,1",
    "2,1",
    "1,2",
    "0,1",
    "1,0",
    "3,99999",
    "-3,2",
    "99999999999999999999",
    "1000000000",
    "1000001",
    "4294967297,1",
    "1,2,3",
    ",",
    "",
    "<end>",
    "<task times>",
    "<number of tasks>",
    "<precedence relations>",
    "<bogus>",
    "<",
    "1 2 3",
    "2 -5",
    "****",
    "------",
    "PRECEDENCE RELATIONS:",
    "REQUESTS/DURATIONS:",
    "RESOURCEAVAILABILITIES:",
    "jobnr.",
    "jobs (incl. supersource/sink ):  0",
    "jobs (incl. supersource/sink ):  99999999",
    "   1        1          1           1",
    "   2        2          0",
    "\u{1a}",
    "\u{feff}",
    "é",
    "\t",
    "\r",
];

#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Insert(usize, String),
    /// Replace the k-th number in the file with this text.
    Number(usize, String),
    Byte(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let number = prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("99999999999999999999999".to_string()),
        Just("1000000000".to_string()),
        (0u64..400).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
    ];
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        any::<usize>().prop_map(Mutation::Delete),
        any::<usize>().prop_map(Mutation::Duplicate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (any::<usize>(), prop::sample::select(NASTY))
            .prop_map(|(a, s)| Mutation::Insert(a, s.to_string())),
        (any::<usize>(), 1u64..60, 1u64..60)
            .prop_map(|(a, i, j)| Mutation::Insert(a, format!("{i},{j}"))),
        (any::<usize>(), number).prop_map(|(k, s)| Mutation::Number(k, s)),
        (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Mutation::Byte(a, b)),
    ]
}

fn apply(data: &[u8], m: &Mutation) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = data.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
    let n = lines.len().max(1);
    match m {
        Mutation::Truncate(at) => return data[..at % (data.len() + 1)].to_vec(),
        Mutation::Byte(at, b) => {
            let mut d = data.to_vec();
            let at = at % (d.len() + 1);
            d.insert(at, *b);
            return d;
        }
        Mutation::Delete(i) if !lines.is_empty() => {
            lines.remove(i % n);
        }
        Mutation::Duplicate(i) if !lines.is_empty() => {
            let l = lines[i % n].clone();
            lines.insert(i % n, l);
        }
        Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
        Mutation::Insert(i, s) => lines.insert(i % (lines.len() + 1), s.as_bytes().to_vec()),
        Mutation::Number(k, s) => {
            // The k-th run of digits, counted over the whole file.
            let mut d = data.to_vec();
            let runs: Vec<(usize, usize)> = {
                let mut runs = Vec::new();
                let mut i = 0;
                while i < d.len() {
                    if d[i].is_ascii_digit() {
                        let start = i;
                        while i < d.len() && d[i].is_ascii_digit() {
                            i += 1;
                        }
                        runs.push((start, i));
                    } else {
                        i += 1;
                    }
                }
                runs
            };
            if let Some(&(a, b)) = runs.get(k % runs.len().max(1)) {
                d.splice(a..b, s.bytes());
            }
            return d;
        }
        _ => {}
    }
    lines.join(&b'\n')
}

/// A random graph on `n` tasks: `(i, j)` pairs in 1..=n, which may include loops, repeats
/// and cycles unless `dag`.
fn graph(dag: bool) -> impl Strategy<Value = (u64, Vec<u64>, Vec<(u64, u64)>)> {
    (1u64..25).prop_flat_map(move |n| {
        let times = prop::collection::vec(0u64..1000, n as usize);
        let edges = prop::collection::vec((1..=n, 1..=n), 0..(3 * n as usize)).prop_map(move |e| {
            if dag {
                e.into_iter()
                    .filter(|(a, b)| a != b)
                    .map(|(a, b)| (a.min(b), a.max(b)))
                    .collect()
            } else {
                e
            }
        });
        (Just(n), times, edges)
    })
}

fn write_in2(n: u64, times: &[u64], edges: &[(u64, u64)]) -> String {
    let mut s = format!("{n}\r\n");
    for t in times {
        s.push_str(&format!("{t}\r\n"));
    }
    for (a, b) in edges {
        s.push_str(&format!("{a},{b}\r\n"));
    }
    s + "-1,-1\r\n\r\nfree text\r\n"
}

fn write_alb(n: u64, times: &[u64], edges: &[(u64, u64)]) -> String {
    let mut s =
        format!("<number of tasks>\r\n{n}\r\n\r\n<cycle time>\r\n1000\r\n\r\n<task times>\r\n");
    for (i, t) in times.iter().enumerate() {
        s.push_str(&format!("{} {t}\r\n", i + 1));
    }
    s.push_str("\r\n<precedence relations>\r\n");
    for (a, b) in edges {
        s.push_str(&format!("{a},{b}\r\n"));
    }
    s + "\r\n<end>\r\n"
}

/// Tasks 1..=n become jobs 2..=n+1, between the dummy source 1 and sink n+2.
fn write_sm(n: u64, times: &[u64], edges: &[(u64, u64)]) -> String {
    let jobs = n + 2;
    let mut succ: Vec<Vec<u64>> = vec![Vec::new(); jobs as usize + 1];
    let mut has_pred = vec![false; jobs as usize + 1];
    for &(a, b) in edges {
        succ[a as usize + 1].push(b + 1);
        has_pred[b as usize + 1] = true;
    }
    for j in 2..=n + 1 {
        if !has_pred[j as usize] {
            succ[1].push(j);
        }
        if succ[j as usize].is_empty() {
            succ[j as usize].push(jobs);
        }
    }
    let mut s = format!(
        "****\njobs (incl. supersource/sink ):  {jobs}\n****\nPRECEDENCE RELATIONS:\njobnr.    #modes  #successors   successors\n"
    );
    for j in 1..=jobs {
        let list: Vec<String> = succ[j as usize].iter().map(u64::to_string).collect();
        s.push_str(&format!(
            "{j:>4}        1   {:>8}   {}\n",
            list.len(),
            list.join("   ")
        ));
    }
    s.push_str("****\nREQUESTS/DURATIONS:\njobnr. mode duration  R 1\n------\n");
    for j in 1..=jobs {
        let d = if j == 1 || j == jobs {
            0
        } else {
            times[j as usize - 2]
        };
        s.push_str(&format!("{j:>3}      1   {d:>3}     0\n"));
    }
    s + "****\nRESOURCEAVAILABILITIES:\n  R 1\n   4\n****\n"
}

// 256 cases each by default; `PROPTEST_CASES=100000` for a long run.
proptest! {
    #[test]
    fn random_bytes_never_panic(data in prop::collection::vec(any::<u8>(), 0..600)) {
        fuzz_all(&data);
    }

    #[test]
    fn random_text_lines_never_panic(lines in prop::collection::vec(prop::sample::select(NASTY), 0..40)) {
        fuzz_all(lines.join("\r\n").as_bytes());
    }

    #[test]
    fn mutated_files_never_panic(
        seed in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..5),
    ) {
        let seeds = seeds();
        let mut data = seed.get(&seeds).clone();
        for m in &mutations {
            data = apply(&data, m);
        }
        fuzz_all(&data);
    }

    /// Anything at all, loops, repeats and cycles included: an error or a valid model.
    #[test]
    fn generated_graphs_with_mistakes_never_panic((n, times, edges) in graph(false)) {
        fuzz_all(write_in2(n, &times, &edges).as_bytes());
        fuzz_all(write_alb(n, &times, &edges).as_bytes());
        // PSPLIB rows cannot hold a loop into the source; the generator keeps to 1..=n.
        fuzz_all(write_sm(n, &times, &edges).as_bytes());
    }

    /// A well-formed acyclic graph is always accepted, with its times and its edges
    /// (repeats dropped), in all three formats.
    #[test]
    fn generated_acyclic_graphs_are_read_exactly((n, times, edges) in graph(true)) {
        let want: BTreeSet<(usize, usize)> =
            edges.iter().map(|&(a, b)| (a as usize - 1, b as usize - 1)).collect();
        for (format, text) in [
            (Format::Salbp, write_in2(n, &times, &edges)),
            (Format::Alb, write_alb(n, &times, &edges)),
            (Format::Psplib, write_sm(n, &times, &edges)),
        ] {
            let g = parse(format, text.as_bytes());
            prop_assert!(g.is_ok(), "{format}: {g:?}\n{text}");
            let g = g.unwrap_or_else(|_| unreachable!());
            prop_assert_eq!(&g.times, &times);
            let got: BTreeSet<(usize, usize)> = g.edges.iter().copied().collect();
            prop_assert_eq!(got.len(), g.edges.len(), "repeated edge kept");
            prop_assert_eq!(&got, &want);
            fuzz_all(text.as_bytes());
        }
    }

    /// A cycle anywhere is refused, and the error names a line holding one of its edges.
    #[test]
    fn cycles_are_refused((n, times, mut edges) in graph(true), back in any::<prop::sample::Index>()) {
        prop_assume!(!edges.is_empty());
        let (a, b) = *back.get(&edges);
        edges.push((b, a));
        let text = write_in2(n, &times, &edges);
        let e = parse(Format::Salbp, text.as_bytes());
        prop_assert!(e.is_err());
        let e = e.err().unwrap_or_else(|| unreachable!());
        prop_assert!(matches!(e.kind, flexteam_import::ErrorKind::Cycle { .. }), "{}", e);
        let line = text.split("\r\n").nth(e.line - 1).unwrap_or_default();
        prop_assert!(line.contains(','), "line {} is `{}`", e.line, line);
    }
}
