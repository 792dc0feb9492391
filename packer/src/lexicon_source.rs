//! Pack-time sources for the lexicon: word frequencies and parts of speech from jieba's default dictionary,
//! the character → plain pinyin table from the `pinyin` crate, a traditional → simplified character table, and
//! the function words. The runtime never sees jieba or pinyin: it reads what [`LexiconBuilder`] wrote.

use std::collections::HashMap;

use jieba_rs::Jieba;
use pinyin::ToPinyin;
use signrt::lexicon::{Letter, LexiconBuilder};

/// Chinese function words omitted when signing (particles, aspect markers).
pub const FUNCTION_WORDS_ZH: &[&str] = &[
    "的", "了", "吗", "呢", "吧", "啊", "着", "过", "地", "得", "嘛", "呀", "哦",
];
/// English function words omitted when signing (articles).
pub const FUNCTION_WORDS_EN: &[(&str, u64)] = &[("the", 50_000), ("a", 40_000), ("an", 8_000)];

/// Traditional → simplified pairs for common characters (pairs of characters, traditional first). Characters
/// whose mapping depends on the word (著, 瞭, 彆 …) are left out: they are kept as written.
pub const TRADITIONAL: &str = "們们謝谢說说這这個个來来時时會会對对為为爲为國国學学愛爱見见電电話话問问張张麼么嗎吗師师\
開开關关門门間间聞闻閱阅車车東东長长馬马鳥鸟魚鱼龍龙風风飛飞書书買买賣卖貝贝錢钱銀银鐵铁鐘钟錯错鋼钢\
語语讀读請请認认識识讓让課课議议論论記记許许設设試试詩诗該该誰谁誠诚調调談谈講讲證证譯译變变護护\
歲岁氣气漢汉灣湾湯汤溫温滿满測测濟济澤泽灑洒點点熱热無无煙烟燈灯爐炉萬万與与兩两嚴严喪丧業业樂乐樣样\
機机權权樹树橋桥標标檢检櫃柜槍枪號号員员嚇吓喚唤單单幾几後后從从復复徵征態态總总應应憶忆懷怀戀恋憂忧\
戰战戲戏掃扫擇择擔担據据擊击擁拥報报場场壞坏壓压壽寿聲声聽听職职聯联裡里裏里製制補补襪袜覺觉親亲觀观\
視视貓猫豬猪貴贵費费資资賽赛質质購购貼贴負负責责軍军輕轻輸输轉转較较載载輛辆過过還还進进運运遠远達达\
邊边遲迟選选遺遗適适遞递鄉乡郵邮醫医鏡镜陽阳陰阴隊队際际隨随險险陳陈陸陆難难雞鸡雖虽雙双離离雲云霧雾\
頭头題题顏颜願愿類类顧顾頁页順顺須须預预領领頻频額额飯饭飲饮館馆餓饿餅饼體体髮发鬆松麗丽黃黄齊齐齒齿\
衛卫術术紅红級级紙纸線线練练組组細细終终結结給给經经統统絕绝網网綠绿續续緊紧編编織织纔才義义習习聖圣\
腦脑腳脚膽胆臉脸舊旧藝艺藥药葉叶蘋苹蘭兰蘇苏華华處处蟲虫規规計计訂订訓训訪访讚赞豐丰趕赶躍跃辦办農农\
鄰邻釘钉針针閉闭閃闪雜杂響响飽饱驗验騎骑驚惊鬧闹魯鲁鳳凤麥麦黨党齡龄亂乱倆俩價价係系備备傳传傷伤償偿\
僅仅優优儲储億亿側侧債债兒儿內内冊册凍冻則则剛刚創创劃划劇剧動动務务勝胜勞劳勢势勵励區区協协廠厂廳厅\
廣广廢废慶庆參参啟启圍围園园圖图團团壯壮夢梦奪夺奮奋婦妇媽妈孫孙寶宝實实寫写寬宽審审尋寻導导屬属島岛\
帶带幣币幹干當当錄录筆笔節节範范築筑簡简籃篮糧粮輩辈鍋锅歡欢歷历殺杀決决沒没況况淚泪淨净潔洁燒烧爺爷\
牆墙獨独獲获現现環环產产畫画發发盡尽監监盤盘礎础確确禮礼種种稱称穩稳窮穷競竞簽签紀纪約约純纯紛纷絲丝\
維维緒绪罷罢羅罗聰聪肅肃膚肤艱艰莊庄蓋盖衝冲襯衬詞词誇夸誤误誌志謊谎貨货販贩貧贫賓宾賺赚贏赢趙赵跡迹\
蹤踪軟软辭辞遊游醜丑釋释鍵键陣阵隱隐靈灵靜静韓韩頓顿颱台飄飘養养騙骗髒脏鬥斗鹽盐麵面龜龟臺台異异劉刘\
楊杨吳吴鄭郑馮冯鄧邓蕭萧蔣蒋韋韦鍾钟龐庞歐欧譚谭裝装幫帮廚厨橫横欄栏歸归殘残滅灭濃浓灘滩爭争猶犹獸兽\
瑪玛療疗癢痒盜盗眾众睜睁礦矿禍祸稅税穀谷窩窝竊窃篩筛緩缓縣县繩绳繼继罰罚羨羡翹翘聳耸脅胁腫肿膠胶艦舰\
蘿萝虧亏蝦虾蠟蜡褲裤襲袭覽览觸触訴诉診诊詢询詳详誕诞誦诵諒谅諸诸謀谋謙谦謹谨譜谱豈岂賀贺賊贼賞赏賠赔\
賢贤賬账賭赌賴赖贈赠趨趋踐践蹟迹軌轨軸轴輔辅輪轮辯辩遙遥邏逻醞酝釀酿銷销鋪铺鍊炼鍛锻鎖锁鎮镇鏈链鑰钥\
鑽钻閒闲閣阁闖闯闊阔陝陕隸隶雛雏靂雳鞏巩韻韵頌颂頒颁頸颈頰颊顆颗顯显颳刮飢饥飾饰餘余餵喂饑饥馳驰駐驻\
駕驾駛驶騷骚驅驱驕骄驢驴骯肮鬍胡鬱郁鮮鲜鯨鲸鳴鸣鴨鸭鴻鸿鵝鹅鷹鹰鹹咸黴霉齣出乾干隻只夠够舉举擠挤擺摆\
攝摄擴扩攜携搶抢撥拨撫抚擬拟擾扰攤摊掛挂換换揮挥損损搖摇撲扑勸劝勻匀嗚呜嘗尝嚐尝噴喷嚮向囑嘱壇坛墊垫\
墳坟壩坝奧奥獎奖妝妆嬰婴嬸婶寧宁寢寝尷尴層层屆届岡冈峽峡嶺岭幟帜庫库廟庙徑径恆恒惡恶惱恼慘惨慣惯慮虑\
憐怜憑凭懇恳懶懒懸悬懼惧戶户捨舍掙挣揚扬碼码樓楼燙烫瓏珑紹绍輯辑週周鬧闹銳锐麼么價价貿贸";

/// The traditional → simplified pairs of [`TRADITIONAL`].
pub fn traditional_pairs() -> impl Iterator<Item = (char, char)> {
    let mut it = TRADITIONAL.chars();
    std::iter::from_fn(move || Some((it.next()?, it.next()?)))
}

/// Plain pinyin of a character without tones, `v` for ü; None when the crate has none or it is not plain ASCII.
pub fn plain_pinyin(c: char) -> Option<String> {
    let p = c.to_pinyin()?.plain().replace('ü', "v");
    (!p.is_empty() && p.bytes().all(|b| b.is_ascii_lowercase())).then_some(p)
}

/// Add the pinyin of every character in CJK Unified Ideographs and Extension A that the pinyin crate knows.
pub fn add_pinyin(b: &mut LexiconBuilder) -> usize {
    let mut n = 0;
    for u in (0x3400u32..=0x4DBF).chain(0x4E00..=0x9FFF) {
        if let Some(c) = char::from_u32(u) {
            if let Some(p) = plain_pinyin(c) {
                b.pinyin(c, &p);
                n += 1;
            }
        }
    }
    n
}

/// Add [`TRADITIONAL`].
pub fn add_traditional(b: &mut LexiconBuilder) {
    for (t, s) in traditional_pairs() {
        b.traditional(t, s);
    }
}

/// jieba's default dictionary as a frequency source.
pub struct JiebaSource {
    jieba: Jieba,
    total: u64,
}

impl Default for JiebaSource {
    fn default() -> Self {
        Self::new()
    }
}

impl JiebaSource {
    /// Load jieba's default dictionary.
    pub fn new() -> Self {
        let jieba = Jieba::new();
        let mut s = JiebaSource { jieba, total: 0 };
        s.total = s.estimate_total();
        s
    }

    /// The segmenter itself (for comparisons).
    pub fn jieba(&self) -> &Jieba {
        &self.jieba
    }

    /// The dictionary's frequency of `word`. jieba-rs keeps frequencies private, so this reads them back through
    /// `suggest_freq`, which for a word that jieba cuts as itself is `exp(ln freq) + 1` (exact up to rounding by
    /// one). Words jieba would split on their own (rare compounds) give None.
    pub fn freq(&self, word: &str) -> Option<u64> {
        if !self.jieba.has_word(word) {
            return None;
        }
        let cut = self.jieba.cut(word, false);
        if cut.len() != 1 {
            return None;
        }
        Some(
            (self.jieba.suggest_freq(word) as u64)
                .saturating_sub(1)
                .max(1),
        )
    }

    /// jieba's part-of-speech tag of a word.
    pub fn pos(&self, word: &str) -> Option<String> {
        let tags = self.jieba.tag(word, false);
        match tags.as_slice() {
            [t] if t.word == word && !t.tag.is_empty() => Some(t.tag.to_string()),
            _ => None,
        }
    }

    /// The dictionary's total frequency (what costs are relative to), recovered from a pair of frequent
    /// single-character words that form no word: jieba gives such a pair `fa * fb / total`.
    pub fn total(&self) -> u64 {
        self.total
    }

    fn estimate_total(&self) -> u64 {
        let mut estimates = Vec::new();
        for pair in ["人我", "他你", "是人", "我他", "年你"] {
            let mut cs = pair.chars();
            let (Some(a), Some(b)) = (cs.next(), cs.next()) else {
                continue;
            };
            let (a, b) = (a.to_string(), b.to_string());
            let (Some(fa), Some(fb)) = (self.freq(&a), self.freq(&b)) else {
                continue;
            };
            if self.jieba.has_word(pair) {
                continue;
            }
            let s = self.jieba.suggest_freq(pair) as f64 - 1.0;
            if s >= 1000.0 {
                estimates.push((fa as f64 * fb as f64 / s) as u64);
            }
        }
        estimates.sort_unstable();
        estimates
            .get(estimates.len() / 2)
            .copied()
            .unwrap_or(60_101_967)
    }

    /// The `top` most frequent jieba words among the tokens jieba cuts from `texts` (Han words only), with their
    /// frequencies and tags, most frequent first (ties by form, so the choice is deterministic).
    pub fn words_in<'t>(
        &self,
        texts: impl IntoIterator<Item = &'t str>,
        top: usize,
    ) -> Vec<SourceWord> {
        let mut seen: HashMap<String, ()> = HashMap::new();
        for t in texts {
            for tok in self.jieba.cut(t, false) {
                if tok.word.chars().all(signrt::lexicon::is_han) && !seen.contains_key(tok.word) {
                    seen.insert(tok.word.to_string(), ());
                }
            }
        }
        let mut words: Vec<SourceWord> = seen
            .into_keys()
            .filter(|w| !FUNCTION_WORDS_ZH.contains(&w.as_str()))
            .filter_map(|w| {
                Some(SourceWord {
                    freq: self.freq(&w)?,
                    pos: self.pos(&w),
                    form: w,
                })
            })
            .collect();
        words.sort_by(|a, b| b.freq.cmp(&a.freq).then_with(|| a.form.cmp(&b.form)));
        words.truncate(top);
        words
    }

    /// A builder holding `words` (sign ids in the given order, from `first_sign`), the Chinese and English
    /// function words, the full pinyin table, the traditional table and letter signs after the words.
    pub fn builder(&self, words: &[SourceWord], first_sign: u32) -> LexiconBuilder {
        let mut b = LexiconBuilder::new();
        b.total_freq(self.total);
        for (i, w) in words.iter().enumerate() {
            b.word(&w.form, first_sign + i as u32, w.freq, w.pos.as_deref());
        }
        for f in FUNCTION_WORDS_ZH {
            if !words.iter().any(|w| w.form == *f) {
                b.function_word(f, self.freq(f).unwrap_or(1000));
            }
        }
        for (f, freq) in FUNCTION_WORDS_EN {
            b.function_word(f, *freq);
        }
        add_pinyin(&mut b);
        add_traditional(&mut b);
        let next = first_sign + words.len() as u32;
        for l in Letter::ALL {
            b.letter(l, next + l as u32);
        }
        b
    }
}

/// A word taken from the source dictionary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceWord {
    pub form: String,
    pub freq: u64,
    pub pos: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use signrt::lexicon::{Lexicon, Segment, Unit};

    #[test]
    fn traditional_table_is_well_formed() {
        let pairs: Vec<_> = traditional_pairs().collect();
        assert_eq!(TRADITIONAL.chars().count() % 2, 0);
        assert!(pairs.len() > 400, "{}", pairs.len());
        for (t, s) in &pairs {
            assert!(
                signrt::lexicon::is_han(*t) && signrt::lexicon::is_han(*s),
                "{t}{s}"
            );
            assert_ne!(t, s);
        }
        // No character is both a traditional key and a simplified value of another pair (no chains).
        let keys: std::collections::HashSet<char> = pairs.iter().map(|p| p.0).collect();
        for (t, s) in &pairs {
            assert!(!keys.contains(s), "{t}→{s} chains");
        }
        // Repeated keys agree.
        let mut map = HashMap::new();
        for (t, s) in &pairs {
            assert_eq!(*map.entry(*t).or_insert(*s), *s, "{t}");
        }
    }

    #[test]
    fn pinyin_is_plain() {
        assert_eq!(plain_pinyin('张').as_deref(), Some("zhang"));
        assert_eq!(plain_pinyin('是').as_deref(), Some("shi"));
        assert_eq!(plain_pinyin('绿').as_deref(), Some("lv"));
        assert_eq!(plain_pinyin('a'), None);
    }

    /// jieba is slow to load in a debug build, so one test checks the whole jieba path.
    #[test]
    fn jieba_source_builds_a_working_lexicon() {
        let src = JiebaSource::new();
        // Frequencies read back match jieba's dict.txt within rounding.
        for (w, f) in [
            ("研究", 35029u64),
            ("生命", 6986),
            ("起源", 1504),
            ("的", 318825),
            ("你好", 725),
        ] {
            let got = src.freq(w).unwrap();
            assert!(got.abs_diff(f) <= 1, "{w}: {got} vs {f}");
        }
        let total = src.total();
        assert!(total.abs_diff(60_101_967) < 600_000, "total {total}");
        assert_eq!(src.pos("研究").as_deref(), Some("vn"));

        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data/text/tatoeba-cmn-en.tsv");
        let (data, corpus) = match std::fs::read_to_string(&path) {
            Ok(d) => (d, true),
            Err(_) => {
                eprintln!(
                    "skipped: {} not found; using a built-in sample",
                    path.display()
                );
                (
                    "Hi.\t你好。\tx\nx\t研究生命起源。\tx\nx\t他说的确实在理。\tx\n".to_string(),
                    false,
                )
            }
        };
        let lines: Vec<&str> = data
            .lines()
            .filter_map(|l| l.split('\t').nth(1))
            .take(3000)
            .collect();
        let mut words = src.words_in(lines.iter().copied(), 800);
        // 3,000 real sentences hold far more than 500 distinct words; the sample only a few.
        assert!(
            words.len() > if corpus { 500 } else { 5 },
            "{}",
            words.len()
        );
        for w in [
            "研究",
            "生命",
            "起源",
            "研究生",
            "命",
            "确实",
            "的确",
            "实在",
            "理",
            "他",
            "说",
            "在",
            "在理",
        ] {
            if !words.iter().any(|x| x.form == w) {
                // 在理 is not in jieba's dictionary: give it a plausible frequency.
                words.push(SourceWord {
                    form: w.into(),
                    freq: src.freq(w).unwrap_or(500),
                    pos: None,
                });
            }
        }
        let bytes = src.builder(&words, 0).build().unwrap();
        assert_eq!(
            bytes,
            src.builder(&words, 0).build().unwrap(),
            "deterministic"
        );
        let lex = Lexicon::parse(&bytes).unwrap();
        assert!(lex.pinyin_chars() > 20_000);
        let show = |text: &str, fmm: bool| -> Vec<String> {
            let mut out: Vec<Segment> = Vec::new();
            if fmm {
                lex.segment_fmm(text, &mut out).unwrap();
            } else {
                lex.segment(text, &mut out).unwrap();
            }
            out.iter()
                .filter(|s| !matches!(s.unit, Unit::Pause { .. }))
                .map(|s| text[s.src.clone()].to_string())
                .collect()
        };
        assert_eq!(show("研究生命起源", false), ["研究", "生命", "起源"]);
        assert_eq!(show("研究生命起源", true), ["研究生", "命", "起源"]);
        assert_eq!(
            show("他说的确实在理", false),
            ["他", "说", "的", "确实", "在理"]
        );
        assert_eq!(
            show("他說的確實在理", false),
            ["他", "說", "的", "確實", "在理"]
        );
        let mut out = Vec::new();
        for l in &lines {
            out.clear();
            lex.segment(l, &mut out).unwrap();
            let mut at = 0;
            for s in &out {
                assert_eq!(s.src.start, at);
                at = s.src.end;
            }
            assert_eq!(at, l.len());
        }
        let mut out = Vec::new();
        lex.segment("张", &mut out).unwrap();
        assert!(
            matches!(out[0].unit, Unit::Spell { .. }) || matches!(out[0].unit, Unit::Sign { .. })
        );
    }
}
