//! The scan for result-like numbers written outside a marker.

use super::markers::{Problem, CLOSE, OPEN};

/// Words after which a number is a reference into the paper (or another
/// document), not a result: `Eq (16)`, `Eqs 64–69`, `Table 1`, `Fig 4`, `§3`.
const REFERENCE_WORDS: &[&str] = &[
    "eq",
    "eqs",
    "equation",
    "equations",
    "table",
    "tables",
    "fig",
    "figs",
    "figure",
    "figures",
    "§",
    "section",
    "sections",
    "evidence",
    "appendix",
    "ref",
    "refs",
    "term",
    "terms",
];

/// The result-like numbers of `text` written outside a marker.
///
/// What is scanned: the text with these parts removed — marker contents and
/// every HTML comment, fenced code blocks (```` ``` ```` … ```` ``` ````,
/// any info string: commands, code, and the unicode `text` blocks that hold
/// formulas with their constants), inline code spans (`` `…` ``:
/// identifiers, paths, commands, check names, formulas), link targets
/// (`](…)`) and bare URLs.
///
/// A *numeral* in what remains is a maximal run of ASCII digits with
/// optional `.digits` parts, `,ddd` thousands groups and an exponent
/// (`e-6`, `E+3`). It is **not** result-like when
/// 1. it is part of a name: the character before it is a letter or `_`
///    (`U1`, `α0`, `α̂1` — a combining mark counts as part of its letter —
///    `TR-BDF2`, `k1`), or it is an integer directly followed by
///    a letter (`3D`, `2h`, `4th`) — a measured value is always written
///    with a space before its unit (`60 s`, `2.3 V`);
/// 2. it is a reference: the word before it is one of `Eq`, `Eqs`,
///    `Equation(s)`, `Table(s)`, `Fig(s)`, `Figure(s)`, `§`, `Section(s)`,
///    `Evidence`, `Appendix`, `Ref(s)`, `Term(s)` (a term of a paper
///    equation), case-insensitive, `.` and `(` allowed between; or it
///    continues such a reference through `–`, `-`,
///    `,`, `/`, `(`, `)`, `and` (`Eqs 22, 27–29`, `Eq (16)`);
/// 3. it numbers an ordered-list item or a heading (`1. ` at the start of
///    a line, after any `#`);
/// 4. it is a formula constant: a one-digit integer that touches (spaces
///    allowed) one of `= + − - / × · ^ ( ) [ ] { } < > ≤ ≥ ² ³ ∈ ± ≈ ≠ ≡ →`
///    and is not followed by `%` or `°` (`E = 1 + (a_L − 1)z/L`, `V/2`,
///    `2×2`); a constant of more digits belongs in code or a `text` block;
/// 5. it is a dimension of a grid or shape: an integer joined without
///    spaces by `×` to another integer (`64×64×128`; not `1750×`);
/// 6. it is a year of a citation: four digits 1900–2099 after a
///    capitalised word or `al.` and before `)`, `;`, `,`, `]`, `.` or the
///    end of the line (`(Nemat-Nasser & Li 2000; Chen & Tan 2008)`).
///
/// The section under a heading `References` (to the next heading) is a
/// bibliography — volumes, pages, years — and is not scanned.
///
/// Every other numeral is result-like — a measured figure (`agrees to
/// 2e-6`, `60 s`, `0.550`), a count (`16 scenes`) or an input (`2.3 V`) —
/// and must sit in a marker, in code, or be rephrased.
pub fn unmarked(text: &str) -> Vec<Problem> {
    let mut problems = Vec::new();
    let mut fenced = false;
    let mut bibliography = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if let Some(heading) = line.strip_prefix('#') {
            bibliography = heading.trim_start_matches('#').trim() == "References";
        }
        if fenced || bibliography {
            continue;
        }
        let prose = strip_non_prose(line);
        for (token, exempt) in numerals(&prose) {
            if !exempt {
                problems.push(Problem {
                    line: i + 1,
                    message: format!(
                        "result-like number `{token}` outside a marker (in: {})",
                        prose.trim()
                    ),
                });
            }
        }
    }
    problems
}

/// `line` with comments, markers' contents, code spans, link targets and
/// URLs replaced by a space.
fn strip_non_prose(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix(OPEN) {
            // Skip the spec, the committed text and the closing comment.
            rest = match after.find(CLOSE) {
                Some(end) => &after[end + CLOSE.len()..],
                None => "",
            };
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix("<!--") {
            rest = after.find("-->").map_or("", |end| &after[end + 3..]);
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix('`') {
            let ticks = 1 + after.chars().take_while(|c| *c == '`').count();
            let fence = "`".repeat(ticks);
            let body = &rest[ticks..];
            rest = body.find(&fence).map_or("", |end| &body[end + ticks..]);
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix("](") {
            rest = after.find(')').map_or("", |end| &after[end + 1..]);
            out.push_str("] ");
        } else if rest.starts_with("http://") || rest.starts_with("https://") {
            let end = rest
                .find(|c: char| c.is_whitespace() || c == ')' || c == '>')
                .unwrap_or(rest.len());
            rest = &rest[end..];
            out.push(' ');
        } else {
            let c = rest.chars().next().unwrap_or(' ');
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// The numerals of `prose` with whether each is exempt (rules of [`unmarked`]).
fn numerals(prose: &str) -> Vec<(String, bool)> {
    let chars: Vec<char> = prose.chars().collect();
    let mut out = Vec::new();
    let mut in_reference = false;
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_ascii_digit() {
            i += 1;
            continue;
        }
        let start = i;
        let mut j = i;
        let mut integer = true;
        while j < chars.len() && chars[j].is_ascii_digit() {
            j += 1;
        }
        loop {
            if j + 1 < chars.len() && chars[j] == '.' && chars[j + 1].is_ascii_digit() {
                integer = false;
                j += 1;
            } else if j + 3 < chars.len() + 1
                && chars[j] == ','
                && chars
                    .get(j + 1..j + 4)
                    .is_some_and(|d| d.iter().all(char::is_ascii_digit))
                && !chars.get(j + 4).is_some_and(char::is_ascii_digit)
            {
                j += 1;
            } else {
                break;
            }
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
        }
        if j < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
            let mut k = j + 1;
            if k < chars.len() && matches!(chars[k], '-' | '+' | '−') {
                k += 1;
            }
            if k < chars.len() && chars[k].is_ascii_digit() {
                integer = false;
                j = k;
                while j < chars.len() && chars[j].is_ascii_digit() {
                    j += 1;
                }
            }
        }
        let token: String = chars[start..j].iter().collect();
        let before = start.checked_sub(1).map(|k| chars[k]);
        let after = chars.get(j).copied();
        let name_part = before.is_some_and(|c| c.is_alphabetic() || c == '_' || is_combining(c))
            || (integer && after.is_some_and(char::is_alphabetic));
        let (word, separators_only) = preceding_word(&chars[..start]);
        let reference_word = REFERENCE_WORDS.contains(&word.to_lowercase().trim_end_matches('.'))
            || chars[..start].iter().rev().find(|c| !c.is_whitespace()) == Some(&'§');
        let reference = reference_word || (in_reference && separators_only);
        let line_start = chars[..start]
            .iter()
            .all(|c| c.is_whitespace() || *c == '#');
        let list_item = line_start
            && matches!(after, Some('.') | Some(')'))
            && chars.get(j + 1).is_none_or(|c| c.is_whitespace());
        let formula_constant = integer && token.len() == 1 && touches_operator(&chars, start, j);
        let shape = integer
            && ((after == Some('×') && chars.get(j + 1).is_some_and(char::is_ascii_digit))
                || (before == Some('×') && start >= 2 && chars[start - 2].is_ascii_digit()));
        let year = integer
            && token.len() == 4
            && (1900..2100).contains(&token.parse::<u32>().unwrap_or(0))
            && (word.starts_with(|c: char| c.is_uppercase()) || word == "al.")
            && after.is_none_or(|c| matches!(c, ')' | ';' | ',' | ']' | '.'));
        in_reference = reference;
        out.push((
            token,
            name_part || reference || list_item || year || formula_constant || shape,
        ));
        i = j;
    }
    out
}

/// A combining mark (the hat of `α̂1`) belongs to the letter before it.
fn is_combining(c: char) -> bool {
    ('\u{300}'..='\u{36f}').contains(&c)
}

/// Mathematical operators: a one-digit integer touching one is a formula constant.
const OPERATORS: &[char] = &[
    '=', '+', '−', '-', '/', '×', '·', '^', '(', ')', '[', ']', '{', '}', '<', '>', '≤', '≥', '²',
    '³', '∈', '±', '≈', '≠', '≡', '→',
];

/// Whether the numeral `chars[start..end]` touches an operator (spaces
/// between allowed) and is not followed by `%` or `°`.
fn touches_operator(chars: &[char], start: usize, end: usize) -> bool {
    let next = chars[end..].iter().find(|c| !c.is_whitespace());
    if matches!(next, Some('%') | Some('°')) {
        return false;
    }
    let prev = chars[..start].iter().rev().find(|c| !c.is_whitespace());
    prev.is_some_and(|c| OPERATORS.contains(c)) || next.is_some_and(|c| OPERATORS.contains(c))
}

/// The word before position `end` (skipping spaces, `(`, `~`), and whether
/// only reference separators (`–`, `-`, `,`, `/`, `(`, `)`, `and`, spaces)
/// lie between `end` and the previous numeral.
fn preceding_word(before: &[char]) -> (String, bool) {
    let mut k = before.len();
    while k > 0 && (before[k - 1].is_whitespace() || matches!(before[k - 1], '(' | '~')) {
        k -= 1;
    }
    let end = k;
    while k > 0 && !before[k - 1].is_whitespace() && !matches!(before[k - 1], '(' | ')') {
        k -= 1;
    }
    // Emphasis and brackets around a word do not change it (`**Eq 53`).
    let word: String = before[k..end].iter().collect();
    // … and so does what it is glued to (`t·Eq`).
    let word = word.trim_matches(|c: char| matches!(c, '*' | '_' | '[' | ']'));
    let word = word
        .rsplit(|c: char| !(c.is_alphanumeric() || c == '.' || c == '§'))
        .next()
        .unwrap_or(word)
        .to_string();
    let mut m = before.len();
    let mut separators_only = false;
    while m > 0 {
        let c = before[m - 1];
        if c.is_ascii_digit() {
            separators_only = true;
            break;
        }
        if c.is_whitespace() || matches!(c, '–' | '-' | ',' | '/' | '(' | ')') {
            m -= 1;
        } else if m >= 3 && before[m - 3..m].iter().collect::<String>() == "and" {
            m -= 3;
        } else {
            break;
        }
    }
    (word, separators_only)
}
