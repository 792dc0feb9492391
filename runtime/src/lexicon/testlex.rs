//! A small test lexicon: common Chinese words with their jieba frequencies, a few English glosses, synonyms,
//! function words, pinyin for the characters the tests spell, and the common traditional characters.

use super::{Letter, LexiconBuilder, Verdict};

/// `form freq pos` (frequencies from jieba's default dictionary; 在理 is not in it and gets a plausible 500).
const WORDS: &str = "研究 35029 vn|研究生 1816 n|生命 6986 vn|命 11603 n|起源 1504 n|他 401339 r|说 219817 v|\
确实 5767 ad|的确 2135 d|在理 500 a|实在 7557 v|在 727915 p|理 6890 n|确 3623 d|实 7258 n|你好 725 l|\
谢谢 1089 nr|我 328841 r|你 234587 r|们 41212 k|我们 98740 r|是 796991 v|学生 30776 n|学 17482 n|生 22579 vn|\
中国 129470 ns|人 313209 n|爱 14878 v|很 69103 zg|好 92543 a|他们 93969 r|今天 15960 t|天气 2657 n|\
朋友 9200 n|喜欢 9783 v|电话 8354 n|问题 55563 n|时候 31521 n|这 261791 r|个 125538 q|这个 61310 r|\
来 161501 v|会 92091 v|对 184674 p|说话 10146 v|国 29996 n|见 58965 v|再见 343 v|一 217830 m|不 360331 d|\
有 423765 v|去 123402 v|吃 36799 v|饭 6331 n|吃饭 3082 v|早上 1211 t|明天 3264 t|什么 59317 r|名字 5359 n|\
叫 43431 v|老师 6415 n|工作 66367 vn|家 41022 q|北京 34488 ns|大学 20025 n|没有 87597 v|知道 42780 v|\
现在 34145 t|时间 33288 n|起 58684 v|源 4016 ng|都 202780 d|和 555815 c|也 307851 d|就 273122 d|\
要 156581 v|想 61904 v|看 66641 v|做 50331 v|上 258101 f|下 108294 f|中 243191 f|大 144099 a|小 57969 a|\
多 98900 m|年 248559 m|月 110207 m|日 78695 m|hello 1000 l|thank you 1000 l|good morning 500 l|good 2000 a|\
morning 800 t|i 5000 r|you 5000 r|love 1000 v|new york 300 ns|new 2000 a";

const FUNCTION: &str =
    "的 318825|了 883634|吗 21245|呢 28623|吧 25526|啊 21810|the 50000|a 40000|an 8000";

const SYNONYMS: &str = "您好 你好|thanks thank you|谢了 谢谢";

const PINYIN: &str =
    "张zhang 是shi 三san 研yan 究jiu 命ming 李li 小xiao 龙long 你ni 好hao 我wo 的de 说shuo \
猫mao 狗gou 王wang 中zhong 爱ai 吃chi 嗯ng 绿lv 学xue 谢xie";

const T2S: &str =
    "們们謝谢說说這这個个來来時时會会對对為为國国學学愛爱見见電电話话問问張张麼么嗎吗師师";

/// The test lexicon's bytes.
pub(crate) fn build() -> Vec<u8> {
    builder().build().expect("test lexicon builds")
}

/// The test lexicon's builder.
pub(crate) fn builder() -> LexiconBuilder {
    let mut b = LexiconBuilder::new();
    b.total_freq(60_101_964);
    for (i, line) in WORDS.split('|').enumerate() {
        let mut parts = line.rsplitn(3, ' ');
        let pos = parts.next().unwrap();
        let freq = parts.next().unwrap().parse().unwrap();
        let form = parts.next().unwrap();
        b.word(form, 100 + i as u32, freq, Some(pos));
    }
    for line in FUNCTION.split('|') {
        let (form, freq) = line.rsplit_once(' ').unwrap();
        b.function_word(form, freq.parse().unwrap());
    }
    for line in SYNONYMS.split('|') {
        let (form, base) = line.split_once(' ').unwrap();
        b.synonym(form, base, None);
    }
    for item in PINYIN.split_whitespace() {
        let mut cs = item.chars();
        let ch = cs.next().unwrap();
        b.pinyin(ch, cs.as_str());
    }
    let t: Vec<char> = T2S.chars().collect();
    for pair in t.chunks(2) {
        b.traditional(pair[0], pair[1]);
    }
    for l in Letter::ALL {
        b.letter(l, 1000 + l as u32);
    }
    // Verdicts on a few signs, so that the corruption tests reach the `signs` section too.
    b.sign_verdict(100, Some(Verdict::Right))
        .sign_verdict(103, Some(Verdict::Wrong))
        .sign_verdict(104, None);
    b
}
