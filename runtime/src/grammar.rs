//! The non-manual grammar rules: from the words of a message and its plan, the spans of time over
//! which a face or head marker is held ([`grammar_spans`]; a yes/no question raises the brows over
//! its clause, a negation shakes the head over the negator and its predicate, …).
//! docs/face-and-grammar.md lists each rule with its source; they await review by Deaf signers. What each marker looks like
//! and how it is layered over the pose is [`crate::nonmanual`]'s; this module only decides where.

use crate::nonmanual::{NonManualKind, NonManualSpan};
use crate::plan::{Plan, PlanInput};

/// Sentence-final particle of a yes/no question.
const QUESTION_PARTICLE: &str = "吗";
/// Question words (whole words, or the first part of one: 什么时候, 哪里, 怎么样, 几点 …).
const WH_WORDS: [&str; 8] = ["什么", "谁", "哪", "怎么", "为什么", "几", "多少", "多久"];
/// 多 before one of these asks "how …" (多高 how tall, 多大 how old, 多远 how far).
const HOW_ADJECTIVES: [&str; 12] = [
    "高", "大", "远", "长", "重", "久", "快", "老", "深", "宽", "厚", "早",
];
/// Words that begin with a question word but ask nothing.
const NOT_WH: [&str; 5] = ["几乎", "哪怕", "怎么办法", "什么都", "谁都"];
/// Negators: head shake over them and the predicate they negate.
const NEGATORS: [&str; 14] = [
    "不",
    "没",
    "没有",
    "别",
    "不要",
    "不用",
    // Signed as one word since the dictionary has it; as 不用, it negates what follows.
    "不必",
    "不是",
    "不会",
    "不能",
    "不想",
    "不可以",
    "甭",
    "未",
];
/// Words beginning with 不 or 没 that are lexicalised, not a negation of what follows.
const NOT_NEGATION: [&str; 22] = [
    "不一样",
    "不要紧",
    "不得了",
    "不过",
    "不错",
    "不久",
    "不但",
    "不仅",
    "不管",
    "不论",
    "不然",
    "不如",
    "不少",
    "不断",
    "不得不",
    "不好意思",
    "不客气",
    "不同",
    "没关系",
    "不一定",
    "不停",
    "没事",
];
/// After a negator, a modal or auxiliary: the predicate is the word after it too.
const AUXILIARIES: [&str; 12] = [
    "会", "能", "想", "要", "可以", "应该", "敢", "愿意", "是", "在", "必须", "需要",
];
/// Answers that affirm: a nod when one stands alone as its clause.
const AFFIRMATIONS: [&str; 14] = [
    "是", "对", "好的", "可以", "是的", "对的", "好", "行", "嗯", "没错", "当然", "对啊", "好啊",
    "是啊",
];

fn is_wh(word: &str) -> bool {
    !NOT_WH.iter().any(|n| word.starts_with(n)) && WH_WORDS.iter().any(|w| word.starts_with(w))
}

fn is_negator(word: &str) -> bool {
    if NOT_NEGATION.contains(&word) || is_a_not_a_word(word) {
        return false;
    }
    NEGATORS.contains(&word)
        || (word.chars().count() >= 2 && (word.starts_with('不') || word.starts_with('没')))
}

/// A negated predicate signed as one word (不喜欢, 没想到: three characters or more beginning
/// with 不 or 没, not lexicalised): its predicate is inside it, so the shake ends with it.
fn negates_itself(word: &str) -> bool {
    word.chars().count() >= 3 && !NEGATORS.contains(&word) && is_negator(word)
}

/// A-not-A across words (去 不 去, 喜 不 喜欢; 有 没有, 要 不要 where the lexicon joins the
/// negator to the repeated word): a yes/no question, not a negation.
fn is_a_not_a(before: &str, negator: &str, after: &str) -> bool {
    if before.is_empty() {
        return false;
    }
    let joined = ["不", "没"]
        .iter()
        .any(|n| negator.strip_prefix(n) == Some(before));
    let split = (negator == "不" || negator == "没")
        && !after.is_empty()
        && (after.starts_with(before) || before.ends_with(after));
    joined || split
}

/// A-not-A inside one word (是不是, 好不好).
fn is_a_not_a_word(word: &str) -> bool {
    let c: Vec<char> = word.chars().collect();
    c.len() == 3 && (c[1] == '不' || c[1] == '没') && c[0] == c[2]
}

/// One word of the message as the rules see it.
#[derive(Clone, Debug)]
struct Word<'t> {
    text: &'t str,
    /// Time of its items in the plan, `(start, end)`; `None` when it was not planned (truncated).
    time: Option<(f32, f32)>,
    /// A sign or a spelled word (it carries meaning on the hands).
    signed: bool,
    pause: Option<Pause>,
}

impl Word<'_> {
    /// A word of the text (not punctuation, not blank).
    fn is_content(&self) -> bool {
        self.pause.is_none() && !self.text.is_empty()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Pause {
    long: bool,
    question: bool,
}

/// The non-manual spans of a planned message, sorted by start: `inputs` are the planner's inputs
/// for `text` and `item_input[k]` says which input produced plan item `k` (`None` for
/// transitions and the truncation item). The rules (docs/face-and-grammar.md, "Grammar on the face"):
/// 1. A sentence ending in `？` or in the particle 吗, or holding an A-not-A form (去不去), is a
///    question over its last clause (from the clause's first word to the end of the question
///    mark's pause): a wh-question (brows down) when that clause holds a question word (or 多
///    before an adjective: 多高) and there is neither 吗 nor A-not-A, else a yes/no question
///    (brows up and head forward).
/// 2. A negator (不, 没, 没有, 别, 不要, … and words beginning with 不 or 没 that are not
///    lexicalised) shakes the head from its start to the end of the predicate it negates: the
///    next signed word of its clause, and the one after when that is a modal or auxiliary; a word
///    of three characters or more that carries its predicate (不喜欢, 没想到) only over itself. The
///    不 of an A-not-A question is not a negation.
/// 3. An affirmation (是, 对, 好的, 可以, …) that is the only word of the first clause of a
///    statement is an answer: a nod over it and the pause after it.
pub fn grammar_spans(
    text: &str,
    inputs: &[PlanInput],
    plan: &Plan,
    item_input: &[Option<usize>],
) -> Vec<NonManualSpan> {
    let mut words: Vec<Word> = inputs
        .iter()
        .map(|inp| {
            let (signed, pause) = match inp {
                PlanInput::Sign { .. } | PlanInput::Spell { .. } => (true, None),
                PlanInput::Pause { long, question, .. } => (
                    false,
                    Some(Pause {
                        long: *long || *question,
                        question: *question,
                    }),
                ),
                _ => (false, None),
            };
            Word {
                text: text.get(inp.src().clone()).unwrap_or("").trim(),
                time: None,
                signed,
                pause,
            }
        })
        .collect();
    for (item, input) in plan.items.iter().zip(item_input) {
        let Some(w) = input.and_then(|i| words.get_mut(i)) else {
            continue;
        };
        w.time = Some(match w.time {
            None => (item.start, item.end()),
            Some((s, _)) => (s, item.end()),
        });
    }
    let mut spans = Vec::new();
    // Sentences end after a long pause (。！？) or at the end of the text.
    let mut start = 0;
    for i in 0..words.len() {
        if words[i].pause.is_some_and(|p| p.long) || i + 1 == words.len() {
            sentence_spans(&words[start..=i], &mut spans);
            start = i + 1;
        }
    }
    spans.retain(|s| s.dur > 0.0);
    spans.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.kind.cmp(&b.kind)));
    spans
}

/// Time from the first to the last timed word of `words`.
fn extent(words: &[Word]) -> Option<(f32, f32)> {
    let first = words.iter().find_map(|w| w.time)?;
    let last = words.iter().rev().find_map(|w| w.time).unwrap_or(first);
    Some((first.0, last.1))
}

fn push(spans: &mut Vec<NonManualSpan>, kind: NonManualKind, (start, end): (f32, f32)) {
    spans.push(NonManualSpan {
        kind,
        start,
        dur: end - start,
    });
}

fn sentence_spans(sentence: &[Word], spans: &mut Vec<NonManualSpan>) {
    // Clauses: split at every pause; the pause belongs to the clause it ends.
    let mut clauses: Vec<std::ops::Range<usize>> = Vec::new();
    let mut from = 0;
    for (i, w) in sentence.iter().enumerate() {
        if w.pause.is_some() || i + 1 == sentence.len() {
            clauses.push(from..i + 1);
            from = i + 1;
        }
    }
    let content = |c: &std::ops::Range<usize>| -> Vec<usize> {
        c.clone().filter(|&k| sentence[k].is_content()).collect()
    };
    // The 不 / 没 of A-not-A forms (by index in the sentence).
    let mut a_not_a = vec![false; sentence.len()];
    for c in &clauses {
        let idx = content(c);
        for k in 1..idx.len() {
            let (b, n) = (idx[k - 1], idx[k]);
            let a = idx.get(k + 1).map_or("", |&a| sentence[a].text);
            if is_a_not_a(sentence[b].text, sentence[n].text, a) {
                a_not_a[n] = true;
            }
        }
    }
    for (k, w) in sentence.iter().enumerate() {
        a_not_a[k] |= is_a_not_a_word(w.text);
    }
    let has_a_not_a = a_not_a.contains(&true);
    // Rule 1: questions, over the last clause that holds words.
    let question_mark = sentence.iter().any(|w| w.pause.is_some_and(|p| p.question));
    let particle = sentence
        .iter()
        .rev()
        .find(|w| w.is_content())
        .is_some_and(|w| w.text == QUESTION_PARTICLE);
    let question = question_mark || particle || has_a_not_a;
    if question {
        let clause = clauses.iter().rev().find(|c| !content(c).is_empty());
        if let Some(c) = clause {
            let words = &sentence[c.clone()];
            if let Some(time) = extent(words) {
                let how = |k: usize| {
                    words[k].text == "多"
                        && words[k + 1..]
                            .iter()
                            .find(|w| w.is_content())
                            .is_some_and(|w| HOW_ADJECTIVES.iter().any(|a| w.text.starts_with(a)))
                };
                let asks = (0..words.len()).any(|k| is_wh(words[k].text) || how(k));
                let wh = !particle && !has_a_not_a && asks;
                if wh {
                    push(spans, NonManualKind::BrowsDown, time);
                } else {
                    push(spans, NonManualKind::BrowsUp, time);
                    push(spans, NonManualKind::HeadForward, time);
                }
            }
        }
    }
    // Rule 2: negation, clause by clause.
    for c in &clauses {
        let idx = content(c);
        for (k, &i) in idx.iter().enumerate() {
            let w = &sentence[i];
            if !is_negator(w.text) || a_not_a[i] {
                continue;
            }
            let Some((t0, mut end)) = w.time else {
                continue;
            };
            let mut after = idx[k + 1..].iter().copied().filter(|&j| sentence[j].signed);
            if negates_itself(w.text) {
                // The predicate is this word's own end.
            } else if let Some(p) = after.next() {
                let through = if AUXILIARIES.contains(&sentence[p].text) {
                    after.next().unwrap_or(p)
                } else {
                    p
                };
                if let Some((_, e)) = sentence[through].time {
                    end = end.max(e);
                }
            }
            push(spans, NonManualKind::HeadShake, (t0, end));
        }
    }
    // Rule 3: an affirmation standing alone as the first clause of a statement.
    if !question {
        if let Some(first) = clauses.first() {
            if let [only] = content(first)[..] {
                let w = &sentence[only];
                if w.signed && AFFIRMATIONS.contains(&w.text) {
                    if let (Some(t), Some((_, e))) = (w.time, extent(&sentence[first.clone()])) {
                        push(spans, NonManualKind::HeadNod, (t.0, e));
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn word_classes() {
        for w in [
            "什么",
            "什么时候",
            "谁",
            "哪里",
            "哪个",
            "怎么样",
            "为什么",
            "几",
            "几点",
            "多少",
        ] {
            assert!(is_wh(w), "{w}");
        }
        for w in ["几乎", "哪怕", "他", "吗", "好"] {
            assert!(!is_wh(w), "{w}");
        }
        for w in ["不", "没有", "别", "不要", "不好", "没去", "不必"] {
            assert!(is_negator(w), "{w}");
        }
        for w in [
            "不错",
            "不客气",
            "不同",
            "没关系",
            "不过",
            "好",
            "不一样",
            "不好意思",
        ] {
            assert!(!is_negator(w), "{w}");
        }
        // A negated predicate signed as one word carries its predicate; a negator before a
        // modal or a verb does not.
        for w in ["不喜欢", "没想到", "不明白"] {
            assert!(is_negator(w) && negates_itself(w), "{w}");
        }
        for w in ["不", "不要", "不可以", "不好", "不一样"] {
            assert!(!negates_itself(w), "{w}");
        }
        assert!(is_a_not_a("去", "不", "去"));
        assert!(is_a_not_a("有", "没", "有"));
        assert!(is_a_not_a("喜", "不", "喜欢"));
        assert!(!is_a_not_a("我", "不", "去"));
        assert!(is_a_not_a("有", "没有", "钱") && is_a_not_a("要", "不要", ""));
        assert!(!is_a_not_a("我", "没有", "钱"));
        assert!(is_a_not_a_word("是不是") && is_a_not_a_word("有没有"));
        assert!(!is_a_not_a_word("不是") && !is_a_not_a_word("是不对"));
    }
}
