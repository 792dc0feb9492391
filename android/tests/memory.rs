//! Heap the phone app holds, measured with a counting allocator: the dictionary read in place
//! (no copy), the app state (avatar, player and its clip cache, lexicon, plan), and a full SMS
//! queue of the longest possible messages. Prints the figures; fails over the budget.
//! (GL buffers live in the driver and are not counted; the dictionary's pages are file-backed.)

use signrt_android::app::{App, Signer, HEAP_BUDGET_BYTES};
use signrt_android::inbox::{Inbox, SmsPart, MAX_MESSAGE_CHARS, MAX_PENDING};

#[global_allocator]
static A: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

#[test]
fn phone_app_heap_stays_in_budget() {
    let base = signrt::alloc_stats::live();
    signrt::alloc_stats::reset_peak();
    let mut app = App::new(Signer::open(DICT).expect("open"));
    let opened = signrt::alloc_stats::live() - base;
    assert!(
        opened < DICT.len() * 8,
        "opening holds {opened} bytes: is the archive being copied?"
    );

    // Worst-case queue: MAX_PENDING messages of the longest SMS, every character 3 bytes.
    let mut inbox = Inbox::new(1);
    let body = "你".repeat(MAX_MESSAGE_CHARS);
    for _ in 0..MAX_PENDING {
        let d = inbox.deliver(&[SmsPart {
            sender: "+4912345678",
            body: &body,
            timestamp_ms: 0,
        }]);
        assert!(matches!(
            d[0],
            signrt_android::inbox::Delivery::Queued { .. }
        ));
    }
    let queued = signrt::alloc_stats::live() - base - opened;
    // Sign for a while (plans, clip cache fill), as on the phone.
    for _ in 0..(30 * 20) {
        app.update(1.0 / 30.0, &mut inbox);
        app.pose().expect("pose");
    }
    let live = signrt::alloc_stats::live() - base;
    let peak = signrt::alloc_stats::peak() - base;
    println!(
        "phone heap: dictionary opened {opened} B (archive {} B mapped, not copied), \
         full queue {queued} B, live after 20 s of signing {live} B, peak {peak} B, \
         clip cache {} B; budget {HEAP_BUDGET_BYTES} B",
        DICT.len(),
        app.signer.cached_bytes()
    );
    assert!(peak <= HEAP_BUDGET_BYTES, "peak heap {peak} B over budget");
}
