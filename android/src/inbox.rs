//! SMS → text → queue, as plain Rust (no Android API): what the broadcast receiver hands over
//! becomes messages in arrival order, in a bounded queue that reports overflow instead of
//! dropping anything silently.
//!
//! Android's telephony stack reassembles a concatenated (multi-part) SMS before it broadcasts
//! `SMS_RECEIVED`: one broadcast carries the PDUs of one message, in order. Older releases could
//! put PDUs of several messages into one broadcast, so [`assemble`] joins *consecutive parts from
//! the same sender* and starts a new message when the sender changes. Parts are joined with no
//! separator: a part boundary falls wherever 153 (GSM 7-bit) or 67 (UCS-2) characters end, often
//! inside a word.

use std::collections::VecDeque;

/// Messages waiting to be signed (not counting the one playing). A full queue refuses the
/// newest message and says so ([`Delivery::Overflow`]); the SMS itself stays in the phone's
/// messaging app, so the user can still read it.
pub const MAX_PENDING: usize = 32;
/// Characters per planned chunk: a long message is signed in chunks of at most this many
/// characters, cut at spaces or punctuation, so the planner's item budget
/// ([`signrt::plan::MAX_PLAN_ITEMS`]) never truncates it (even fully fingerspelt, 240
/// characters are far under the budget).
pub const CHUNK_CHARS: usize = 240;
/// Concatenated SMS have at most 255 parts (one-byte counter in the UDH).
pub const MAX_PARTS: usize = 255;
/// Longest body one message can have: 255 parts × 153 characters. Longer input (not a real
/// SMS) is refused as [`Delivery::TooLong`] rather than cut.
pub const MAX_MESSAGE_CHARS: usize = MAX_PARTS * 153;
/// Played messages kept for replay and for a notification tapped later.
pub const HISTORY: usize = 8;

/// One PDU's worth of a received SMS, as the receiver reads it (`SmsMessage`).
#[derive(Clone, Debug, PartialEq)]
pub struct SmsPart<'a> {
    pub sender: &'a str,
    pub body: &'a str,
    pub timestamp_ms: i64,
}

/// A whole message: consecutive parts of one sender, joined and normalised.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    pub id: u64,
    pub sender: String,
    pub timestamp_ms: i64,
    /// Whitespace (newlines, tabs, runs of spaces) collapsed to single spaces, control
    /// characters removed, trimmed.
    pub text: String,
}

impl Message {
    /// The text cut into chunks of at most [`CHUNK_CHARS`] characters.
    pub fn chunks(&self) -> Vec<&str> {
        chunks(&self.text, CHUNK_CHARS)
    }
}

/// What became of one assembled message.
#[derive(Clone, Debug, PartialEq)]
pub enum Delivery {
    /// In the queue, to be signed after the ones before it.
    Queued { id: u64 },
    /// Nothing to sign (empty or whitespace only); not queued.
    Empty,
    /// The queue was full ([`MAX_PENDING`]): not queued. The app shows the count and the
    /// notification says so; the id still opens it from the notification.
    Overflow { id: u64 },
    /// More than [`MAX_PARTS`] parts or [`MAX_MESSAGE_CHARS`] characters: not an SMS.
    TooLong { chars: usize },
}

/// Joins consecutive parts of one sender into messages, in order.
pub fn assemble<'a>(parts: &[SmsPart<'a>]) -> Vec<(SmsPart<'a>, String, usize)> {
    let mut out: Vec<(SmsPart<'a>, String, usize)> = Vec::new();
    for p in parts {
        match out.last_mut() {
            Some((first, body, n)) if first.sender == p.sender => {
                body.push_str(p.body);
                *n += 1;
            }
            _ => out.push((p.clone(), p.body.to_string(), 1)),
        }
    }
    out
}

/// Collapse whitespace runs to one space, drop control characters, trim.
pub fn normalize(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut space = false;
    for c in text.chars() {
        if c.is_whitespace() {
            space = !out.is_empty();
        } else if !c.is_control() {
            if space {
                out.push(' ');
                space = false;
            }
            out.push(c);
        }
    }
    out
}

/// Cut `text` into pieces of at most `max_chars` characters (at least 1), preferring to cut
/// after a space or sentence punctuation (ASCII and CJK); a word longer than `max_chars` is cut
/// inside. Pieces are trimmed; joined with spaces they hold every non-space character of `text`
/// in order.
pub fn chunks(text: &str, max_chars: usize) -> Vec<&str> {
    let max = max_chars.max(1);
    let mut out = Vec::new();
    let mut rest = text.trim();
    while !rest.is_empty() {
        // Byte offset just past the `max`-th character, or the end.
        let limit = rest.char_indices().nth(max).map_or(rest.len(), |(i, _)| i);
        if limit == rest.len() {
            out.push(rest);
            break;
        }
        let window = &rest[..limit];
        let cut = window
            .char_indices()
            .filter(|&(_, c)| c == ' ' || is_break_punct(c))
            .map(|(i, c)| i + c.len_utf8())
            .next_back()
            .filter(|&i| i > 0)
            .unwrap_or(limit);
        out.push(rest[..cut].trim_end());
        rest = rest[cut..].trim_start();
    }
    out.retain(|s| !s.is_empty());
    out
}

fn is_break_punct(c: char) -> bool {
    matches!(
        c,
        '.' | ',' | ';' | ':' | '!' | '?' | '。' | '，' | '、' | '；' | '：' | '！' | '？'
    )
}

/// The bounded queue of messages to sign, plus the last few played.
#[derive(Clone, Debug)]
pub struct Inbox {
    pending: VecDeque<Message>,
    history: VecDeque<Message>,
    next_id: u64,
    overflowed: u64,
    received: u64,
    play_now: Option<Message>,
}

impl Inbox {
    /// `first_id`: ids count up from here. The app seeds it with the wall clock in milliseconds
    /// so that ids stay unique across process restarts (a notification may outlive the process).
    pub fn new(first_id: u64) -> Inbox {
        Inbox {
            pending: VecDeque::with_capacity(MAX_PENDING),
            history: VecDeque::with_capacity(HISTORY),
            next_id: first_id.max(1),
            overflowed: 0,
            received: 0,
            play_now: None,
        }
    }

    /// Hand over the parts of one broadcast; one [`Delivery`] per assembled message, in order.
    pub fn deliver(&mut self, parts: &[SmsPart]) -> Vec<Delivery> {
        assemble(parts)
            .into_iter()
            .map(|(first, body, n)| {
                self.received += 1;
                let chars = body.chars().count();
                if n > MAX_PARTS || chars > MAX_MESSAGE_CHARS {
                    self.overflowed += 1;
                    return Delivery::TooLong { chars };
                }
                let text = normalize(&body);
                if text.is_empty() {
                    return Delivery::Empty;
                }
                let id = self.next_id;
                self.next_id += 1;
                let m = Message {
                    id,
                    sender: first.sender.chars().take(32).collect(),
                    timestamp_ms: first.timestamp_ms,
                    text,
                };
                if self.pending.len() >= MAX_PENDING {
                    self.overflowed += 1;
                    // Kept where a tapped notification can still find it.
                    self.remember(m);
                    Delivery::Overflow { id }
                } else {
                    self.pending.push_back(m);
                    Delivery::Queued { id }
                }
            })
            .collect()
    }

    /// The next message to sign, oldest first; it moves to the history.
    pub fn pop(&mut self) -> Option<Message> {
        let m = self.pending.pop_front()?;
        self.remember(m.clone());
        Some(m)
    }

    fn remember(&mut self, m: Message) {
        if self.history.len() >= HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(m);
    }

    /// A tapped notification: the message `id` to play at once. Taken out of the queue if it
    /// is still waiting (so it is not signed twice); found in the history if it was played or
    /// refused for overflow; otherwise (the process was restarted since) rebuilt from the
    /// notification's own copy of `sender` and `text`. `None` if that text is empty.
    pub fn open(&mut self, id: u64, sender: &str, text: &str) -> Option<Message> {
        if let Some(i) = self.pending.iter().position(|m| m.id == id) {
            let m = self.pending.remove(i)?;
            self.remember(m.clone());
            return Some(m);
        }
        if let Some(m) = self.history.iter().find(|m| m.id == id) {
            return Some(m.clone());
        }
        let text = normalize(text);
        if text.is_empty() {
            return None;
        }
        let m = Message {
            id,
            sender: sender.chars().take(32).collect(),
            timestamp_ms: 0,
            text,
        };
        self.remember(m.clone());
        Some(m)
    }

    /// Text of a waiting or remembered message (for the notification).
    pub fn text(&self, id: u64) -> Option<&str> {
        self.message(id).map(|m| m.text.as_str())
    }

    /// A waiting or remembered message.
    pub fn message(&self, id: u64) -> Option<&Message> {
        self.pending
            .iter()
            .chain(self.history.iter())
            .find(|m| m.id == id)
    }

    /// [`Inbox::open`], kept for the player to start at its next frame (the tap arrives on the
    /// UI thread, the player runs on the render thread). Whether there was anything to play.
    pub fn request_play_now(&mut self, id: u64, sender: &str, text: &str) -> bool {
        match self.open(id, sender, text) {
            Some(m) => {
                self.play_now = Some(m);
                true
            }
            None => false,
        }
    }

    /// The message a tapped notification asked for, once.
    pub fn take_play_now(&mut self) -> Option<Message> {
        self.play_now.take()
    }

    pub fn pending(&self) -> usize {
        self.pending.len()
    }

    /// Messages refused since start (queue full or too long); shown on screen.
    pub fn overflowed(&self) -> u64 {
        self.overflowed
    }

    /// Messages assembled since start (queued, refused or empty).
    pub fn received(&self) -> u64 {
        self.received
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part<'a>(sender: &'a str, body: &'a str, ts: i64) -> SmsPart<'a> {
        SmsPart {
            sender,
            body,
            timestamp_ms: ts,
        }
    }

    fn queued(d: &[Delivery]) -> Vec<u64> {
        d.iter()
            .filter_map(|d| match d {
                Delivery::Queued { id } => Some(*id),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn multipart_parts_join_without_separator_and_split_by_sender() {
        let mut inbox = Inbox::new(100);
        let d = inbox.deliver(&[
            part("+4911", "Meet me tomorr", 5),
            part("+4911", "ow at the stat", 6),
            part("+4911", "ion.", 7),
            part("+4922", "你好", 8),
        ]);
        assert_eq!(queued(&d), vec![100, 101]);
        let a = inbox.pop().unwrap();
        assert_eq!(a.text, "Meet me tomorrow at the station.");
        assert_eq!(a.sender, "+4911");
        assert_eq!(a.timestamp_ms, 5, "the first part's time");
        let b = inbox.pop().unwrap();
        assert_eq!((b.sender.as_str(), b.text.as_str()), ("+4922", "你好"));
        assert!(inbox.pop().is_none());
    }

    #[test]
    fn arrival_order_is_kept_across_broadcasts() {
        let mut inbox = Inbox::new(1);
        for i in 0..10 {
            let body = format!("message {i}");
            // Timestamps out of order on purpose: the queue follows arrival, not the SMSC clock.
            inbox.deliver(&[part("+1", &body, 1000 - i)]);
        }
        let texts: Vec<String> = std::iter::from_fn(|| inbox.pop()).map(|m| m.text).collect();
        let want: Vec<String> = (0..10).map(|i| format!("message {i}")).collect();
        assert_eq!(texts, want);
    }

    #[test]
    fn empty_and_whitespace_bodies_are_not_queued() {
        let mut inbox = Inbox::new(1);
        let d = inbox.deliver(&[part("+1", "", 0)]);
        assert_eq!(d, vec![Delivery::Empty]);
        let d = inbox.deliver(&[part("+1", " \r\n\t ", 0), part("+1", "\u{7}", 0)]);
        assert_eq!(d, vec![Delivery::Empty]);
        assert_eq!(inbox.pending(), 0);
        assert_eq!(inbox.overflowed(), 0, "empty is not overflow");
        let d = inbox.deliver(&[part("+1", "  two\r\nlines\t here ", 0)]);
        assert_eq!(queued(&d).len(), 1);
        assert_eq!(inbox.pop().unwrap().text, "two lines here");
    }

    #[test]
    fn full_queue_refuses_the_newest_and_counts_it() {
        let mut inbox = Inbox::new(1);
        for i in 0..MAX_PENDING {
            let d = inbox.deliver(&[part("+1", &format!("m{i}"), 0)]);
            assert!(matches!(d[0], Delivery::Queued { .. }));
        }
        let d = inbox.deliver(&[part("+1", "one too many", 0)]);
        let Delivery::Overflow { id } = d[0] else {
            panic!("expected overflow, got {d:?}");
        };
        assert_eq!(inbox.pending(), MAX_PENDING, "the bound holds");
        assert_eq!(inbox.overflowed(), 1);
        // The refused message is still reachable from its notification.
        assert_eq!(inbox.text(id), Some("one too many"));
        // The queued ones are intact and in order.
        assert_eq!(inbox.pop().unwrap().text, "m0");
        let d = inbox.deliver(&[part("+1", "fits again", 0)]);
        assert!(matches!(d[0], Delivery::Queued { .. }));
        let last = std::iter::from_fn(|| inbox.pop()).last().unwrap();
        assert_eq!(last.text, "fits again");
    }

    #[test]
    fn very_long_messages_are_chunked_not_cut() {
        let word = "abcdefg ";
        let body: String = word.repeat(MAX_MESSAGE_CHARS / word.len());
        let parts: Vec<String> = body
            .as_bytes()
            .chunks(153)
            .map(|c| String::from_utf8(c.to_vec()).unwrap())
            .collect();
        let parts: Vec<SmsPart> = parts.iter().map(|b| part("+1", b, 0)).collect();
        assert!(parts.len() <= MAX_PARTS);
        let mut inbox = Inbox::new(1);
        let d = inbox.deliver(&parts);
        assert_eq!(queued(&d).len(), 1);
        let m = inbox.pop().unwrap();
        let c = m.chunks();
        assert!(c.len() > 100);
        assert!(c.iter().all(|s| s.chars().count() <= CHUNK_CHARS));
        assert!(
            c.iter().all(|s| s.split(' ').all(|w| w == "abcdefg")),
            "cut at spaces, never inside a word"
        );
        assert_eq!(c.join(" "), m.text, "nothing lost");

        let too_long = "x".repeat(MAX_MESSAGE_CHARS + 1);
        let d = inbox.deliver(&[part("+1", &too_long, 0)]);
        assert_eq!(
            d,
            vec![Delivery::TooLong {
                chars: MAX_MESSAGE_CHARS + 1
            }]
        );
        assert_eq!(inbox.overflowed(), 1, "reported, not silent");
    }

    #[test]
    fn chunks_cut_cjk_at_punctuation_and_long_words_inside() {
        let t = "我明天去北京。你好，谢谢！";
        assert_eq!(chunks(t, 8), vec!["我明天去北京。", "你好，谢谢！"]);
        assert_eq!(chunks("abcdefghij", 4), vec!["abcd", "efgh", "ij"]);
        assert_eq!(chunks("  ", 4), Vec::<&str>::new());
        assert_eq!(chunks("short", 240), vec!["short"]);
        // Multi-byte characters are never split.
        let s = "é".repeat(10);
        assert!(chunks(&s, 3).iter().all(|c| c.chars().count() <= 3));
        assert_eq!(chunks(&s, 3).concat(), s);
    }

    #[test]
    fn open_takes_a_waiting_message_out_of_the_queue() {
        let mut inbox = Inbox::new(1);
        let ids = queued(&inbox.deliver(&[part("+1", "first", 0)]));
        let ids2 = queued(&inbox.deliver(&[part("+2", "second", 0)]));
        let m = inbox.open(ids2[0], "", "").unwrap();
        assert_eq!(m.text, "second");
        assert_eq!(inbox.pending(), 1, "not signed twice");
        assert_eq!(inbox.pop().unwrap().id, ids[0]);
        // Played already: found in the history.
        assert_eq!(inbox.open(ids[0], "", "").unwrap().text, "first");
        // Unknown id (process restarted): rebuilt from the notification's copy.
        let m = inbox.open(999, "+3", " from the\nnotification ").unwrap();
        assert_eq!((m.id, m.text.as_str()), (999, "from the notification"));
        assert!(inbox.open(1000, "+3", "  ").is_none());
        assert!(inbox.request_play_now(999, "", ""));
        assert_eq!(inbox.take_play_now().map(|m| m.id), Some(999));
        assert_eq!(inbox.take_play_now(), None, "once");
        assert!(!inbox.request_play_now(1001, "", " "));
    }
}
