//! Reading one part of a sign's 打法 (the national dictionary's written description of how a
//! sign is made) into [`Fact`]s: which hand, its handshape and form, where its palm, fingertips
//! and thumb web point, where it is, how it moves and how often, and what the face and head do.
//!
//! The text is cut into clauses at `，`, `；` and `。` (a `；` or `。` also ends what a named hand
//! was doing); bracketed alternatives （或…） and sentences of use (也用于…, 也可以…) are left
//! out. Each clause is read from its start by the readers below, each consuming a phrase of the
//! vocabulary the book uses; whatever no reader consumes is the clause's unread rest, so a
//! clause is read whole or marked. Explanations (表示…, 如…状, 仿…) are read as notes.

/// A direction in the signer's frame: +x the signer's left, +y up, +z forward (out); each
/// component −1, 0 or 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dir(pub i8, pub i8, pub i8);

impl Dir {
    pub const UP: Dir = Dir(0, 1, 0);
    pub const DOWN: Dir = Dir(0, -1, 0);
    pub const OUT: Dir = Dir(0, 0, 1);
    pub const IN: Dir = Dir(0, 0, -1);
    pub const LEFT: Dir = Dir(1, 0, 0);
    pub const RIGHT: Dir = Dir(-1, 0, 0);
    pub const ZERO: Dir = Dir(0, 0, 0);

    pub fn neg(self) -> Dir {
        Dir(-self.0, -self.1, -self.2)
    }
    /// Mirrored across the midline (left ↔ right).
    pub fn mirror(self) -> Dir {
        Dir(-self.0, self.1, self.2)
    }
    pub fn add(self, o: Dir) -> Dir {
        let c = |a: i8, b: i8| (a + b).clamp(-1, 1);
        Dir(c(self.0, o.0), c(self.1, o.1), c(self.2, o.2))
    }
    pub fn is_zero(self) -> bool {
        self == Dir::ZERO
    }
    pub fn dot(self, o: Dir) -> i32 {
        self.0 as i32 * o.0 as i32 + self.1 as i32 * o.1 as i32 + self.2 as i32 * o.2 as i32
    }
    pub fn cross(self, o: Dir) -> Dir {
        let (a, b) = (
            [self.0 as i32, self.1 as i32, self.2 as i32],
            [o.0 as i32, o.1 as i32, o.2 as i32],
        );
        let c = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        Dir(
            c[0].clamp(-1, 1) as i8,
            c[1].clamp(-1, 1) as i8,
            c[2].clamp(-1, 1) as i8,
        )
    }
    /// The largest component alone (the axis it is nearest).
    pub fn main_axis(self) -> Dir {
        // Priority where components tie: up/down, then out/in, then left/right.
        if self.1 != 0 {
            Dir(0, self.1, 0)
        } else if self.2 != 0 {
            Dir(0, 0, self.2)
        } else {
            Dir(self.0, 0, 0)
        }
    }
    /// The description's direction words (`up-left`, `out`).
    pub fn words(self) -> String {
        let mut w = Vec::new();
        match self.1 {
            1 => w.push("up"),
            -1 => w.push("down"),
            _ => {}
        }
        match self.2 {
            1 => w.push("out"),
            -1 => w.push("in"),
            _ => {}
        }
        match self.0 {
            1 => w.push("left"),
            -1 => w.push("right"),
            _ => {}
        }
        w.join("-")
    }
}

/// A direction as the book words it, some relative to the hand that makes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Toward {
    Abs(Dir),
    /// 两侧 / 外侧 / 一侧 / 侧方: toward the hand's own side.
    OwnSide,
    /// 中间 / 内侧: toward the midline.
    Midline,
    /// 斜前方 and the like: forward and toward the midline.
    ForwardInward,
}

impl Toward {
    /// The direction for the hand on the right (`right`) or the left.
    pub fn for_hand(self, right: bool) -> Dir {
        let side = if right { Dir::RIGHT } else { Dir::LEFT };
        match self {
            Toward::Abs(d) => d,
            Toward::OwnSide => side,
            Toward::Midline => side.neg(),
            Toward::ForwardInward => Dir::OUT.add(side.neg()),
        }
    }
}

/// Which hand a clause speaks of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Who {
    /// 一手: either hand, signed with the dominant one.
    One,
    Right,
    Left,
    Both,
}

/// How a flat hand (or an extended finger) is held: the book's 平伸, 横伸, 直立, 侧立, 横立,
/// 斜伸, 斜立, 垂立.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// Fingers forward, palm down.
    Level,
    /// Fingers across the body, palm down.
    Across,
    /// Fingers up.
    Upright,
    /// Fingers forward, the palm toward the midline.
    Sideways,
    /// Fingers across, upright edge: the palm in.
    AcrossUpright,
    /// Fingers forward and across, slanting.
    Slanting,
    /// Fingers up and forward.
    SlantingUp,
    /// Fingers down.
    Hanging,
}

/// Which part of the hand an orientation phrase names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facet {
    Palm,
    Back,
    Tips,
    /// 虎口 / 拳眼: the web between thumb and index, the thumb's side of the hand.
    Web,
}

/// How the two hands stand to each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pair {
    /// 掌心相对 / 掌心左右相对 / 拳心相对.
    PalmsFacing,
    /// 掌心上下相对: the right palm down over the left palm up.
    PalmsUpDown,
    /// 掌心相贴 / 合十: palms together.
    PalmsTogether,
    /// 手背相对.
    BacksFacing,
    /// 指尖相对 / 指尖左右相对 / 拳面相对.
    TipsFacing,
    /// 指尖相抵 / 指尖相触 / 指尖相接.
    TipsTouching,
    /// 虎口相对.
    WebsFacing,
    /// 一上一下: right above.
    RightAbove,
    /// 一前一后: right in front.
    RightInFront,
    /// 交叉 / 交叉相搭 / 相搭: crossed, touching.
    Crossed,
    /// 相碰 / 互碰 / 相挨 / 相贴 / 相抵 / 靠拢 / 并排: the hands meet.
    Meet,
}

/// How big a movement is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extent {
    Small,
    Medium,
    Large,
}

/// A movement's kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Along a direction.
    Straight(Toward, Extent),
    /// Along a direction, bulging.
    Arc(Toward, Extent),
    /// Round an axis (a turn of the circle in the plane perpendicular to it).
    Circle(Dir, Extent),
    /// To and fro along an axis (晃动, 摆动, 上下移动): strokes out and back.
    Shake(Dir),
    /// A short stroke onto the place and back (点, 碰, 敲, 拍, 按): toward the body or the base.
    Tap,
}

/// One thing a clause says.
#[derive(Clone, Debug, PartialEq)]
pub enum Fact {
    Subject(Who),
    /// A handshape of the generator's table.
    Shape(&'static str),
    Form(Form),
    Facing(Facet, Toward),
    Pair(Pair),
    /// A place on the body, or on the other hand (`other-…`), with whether the hand touches it.
    Place {
        place: &'static str,
        touch: bool,
    },
    /// Where a movement ends: a place.
    EndPlace {
        place: &'static str,
        touch: bool,
    },
    /// Where a movement starts or ends given only as a direction (从上向下: from above).
    Move(Motion),
    Repeat(u32),
    /// The hand's shape changes into this over the movement (撮合, 张开, 握拳).
    ToShape(&'static str),
    /// The fingers bend and straighten (弯动), or pinch and open (捏动, 开合), `n` times.
    Flex(&'static str),
    /// The fingers flutter or rub (互捻, 抖动 of the fingers).
    Wiggle,
    /// The wrist turns (翻转, 转腕), optionally to a stated facing that follows.
    Turn,
    Together,
    Alternating,
    /// The hand holds still (左手不动).
    Still,
    Face(&'static str),
    Head(&'static str),
    Mouth(&'static str),
    /// An explanation or a note (表示…, 如…状): read, nothing to sign.
    Note,
    /// The two hands form a character or a shape (搭成“人”字形): the hands meet.
    Compose(&'static str),
}

/// The manual alphabet's handshapes, as the default dictionary's letters make them
/// (`assets/signs/csl.toml`; a test holds the two the same), for 打手指字母“X”的指式.
pub const LETTER_SHAPES: [(&str, &str); 30] = [
    ("ZH", "hook2"),
    ("CH", "cee"),
    ("SH", "fist"),
    ("NG", "finger23"),
    ("A", "thumb-out"),
    ("B", "finger2345-thumbin"),
    ("C", "cee"),
    ("D", "hook2"),
    ("E", "claw"),
    ("F", "finger23"),
    ("G", "finger2"),
    ("H", "finger23"),
    ("I", "finger5"),
    ("J", "finger5"),
    ("K", "thumb-index-middle"),
    ("L", "L"),
    ("M", "finger234"),
    ("N", "finger23"),
    ("O", "o"),
    ("P", "finger2"),
    ("Q", "pinch"),
    ("R", "cross23"),
    ("S", "fist"),
    ("T", "flat-bent"),
    ("U", "finger23"),
    ("V", "finger23spread"),
    ("W", "finger234"),
    ("X", "hook2"),
    ("Y", "thumb-pinky"),
    ("Z", "finger2"),
];

/// Handshape phrases, longest first where one starts another, and the table's shape for each.
/// A phrase ending in a form word (直立, 横伸…) leaves the form to [`FORMS`].
const SHAPES: [(&str, &str); 95] = [
    ("五指捏成圆形", "o"),
    ("五指捏成球形", "o"),
    ("五指搭成圆形", "o"),
    ("五指成圆形", "o"),
    ("五指成半圆形", "cee"),
    ("五指成“”形", "cee"),
    ("五指成“∩”形", "cee"),
    ("五指成“∪”形", "cee"),
    ("五指成“U”形", "cee"),
    ("五指成“C”形", "cee"),
    ("五指弯曲张开", "claw"),
    ("五指微曲张开", "curved"),
    ("五指直立张开", "finger2345"),
    ("五指张开", "finger2345"),
    ("五指撮合", "bunch"),
    ("五指微曲", "curved"),
    ("五指弯曲", "claw"),
    ("五指并拢", "flat"),
    ("五指伸直", "flat"),
    ("五指收拢", "bunch"),
    ("手背拱起", "curved"),
    ("拇、食、中指相捏", "pinch3"),
    ("拇、食、中指捏合", "pinch3"),
    ("拇、食、中指伸出", "thumb-index-middle"),
    ("拇、食、中指直立", "thumb-index-middle"),
    ("拇、食、小指直立", "thumb-index-pinky"),
    ("拇、食、小指伸出", "thumb-index-pinky"),
    ("拇、食指捏成小圆形", "ring"),
    ("拇、食指捏成圆形", "ring"),
    ("拇、食指搭成圆形", "ring"),
    ("拇、食指成小圆形", "ring"),
    ("拇、食指成圆形", "ring"),
    ("拇、食指套环", "ring"),
    ("拇、食指成大圆形", "c-index"),
    ("拇、食指成半圆形", "c-index"),
    ("拇、食指张开仿“”形", "c-index"),
    ("拇、食指成“”形", "c-index"),
    ("拇、食指成“C”形", "c-index"),
    ("拇、食指张开", "c-index"),
    ("拇、食指微张", "c-index"),
    ("拇、食指弯曲", "c-index"),
    ("拇、食指相捏", "pinch"),
    ("拇、食指捏合", "pinch"),
    ("拇、中指相捏", "pinch"),
    ("拇、小指相捏", "pinch"),
    ("拇、中、无名指相捏", "pinch3"),
    ("拇、小指直立", "thumb-pinky"),
    ("拇、小指伸出", "thumb-pinky"),
    ("伸拇、食、中指", "thumb-index-middle"),
    ("伸拇、食、小指", "thumb-index-pinky"),
    ("伸拇、食、无名、小指", "thumb-index-pinky"),
    ("伸拇、小指", "thumb-pinky"),
    ("伸拇、食指", "L"),
    ("伸食、中、无名、小指", "finger2345-thumbin"),
    ("伸食、中、无名指", "finger234"),
    ("伸食、中指", "finger23spread"),
    ("伸食、小指", "horns"),
    ("伸中、无名、小指", "finger345"),
    ("伸拇指", "thumb-out"),
    ("伸食指", "finger2"),
    ("伸小指", "finger5"),
    ("伸中指", "finger2"),
    ("食、中、无名、小指直立分开", "finger2345-thumbin"),
    ("食、中、无名、小指横伸分开", "finger2345-thumbin"),
    ("食、中、无名、小指分开", "finger2345-thumbin"),
    ("食、中、无名、小指并拢", "flat"),
    ("食、中、无名、小指弯曲", "flat-bent"),
    ("食、中、无名指直立分开", "finger234"),
    ("食、中、无名指分开", "finger234"),
    ("食、中、无名指直立", "finger234"),
    ("中、无名、小指直立分开", "finger345"),
    ("中、无名、小指横伸分开", "finger345"),
    ("中、无名、小指分开", "finger345"),
    ("中、无名、小指横伸", "finger345"),
    ("中、无名、小指直立", "finger345"),
    ("食、中指直立分开", "finger23spread"),
    ("食、中指横伸分开", "finger23spread"),
    ("食、中指微曲分开", "bent23"),
    ("食、中指分开", "finger23spread"),
    ("食、中指直立并拢", "finger23"),
    ("食、中指横伸并拢", "finger23"),
    ("食、中指并拢", "finger23"),
    ("食、中指直立相叠", "cross23"),
    ("食、中指横伸相叠", "cross23"),
    ("食、中指相叠", "cross23"),
    ("食、中指弯曲", "bent23"),
    ("食、中指微曲", "bent23"),
    ("食指弯曲如钩", "hook2"),
    ("食指弯曲", "hook2"),
    ("食指微曲", "hook2"),
    ("握拳屈肘", "fist"),
    ("握拳", "fist"),
    ("抱拳", "fist"),
    ("虚握", "hollow"),
    ("空心拳", "hollow"),
];

/// Shape phrases that are a finger (or fingers) and a form: 食指直立 is the index extended,
/// upright. The form follows in [`FORMS`].
const FINGER_SUBJECTS: [(&str, &str); 6] = [
    ("食、中指", "finger23"),
    ("拇、食指", "L"),
    ("拇、小指", "thumb-pinky"),
    ("食指", "finger2"),
    ("拇指", "thumb-out"),
    ("小指", "finger5"),
];

const FORMS: [(&str, Form); 11] = [
    ("平伸", Form::Level),
    ("平放", Form::Level),
    ("横伸", Form::Across),
    ("直立", Form::Upright),
    ("竖立", Form::Upright),
    ("侧立", Form::Sideways),
    ("侧伸", Form::Sideways),
    ("横立", Form::AcrossUpright),
    ("斜伸", Form::Slanting),
    ("斜立", Form::SlantingUp),
    ("垂立", Form::Hanging),
];

/// Direction words, longest first.
const DIRECTIONS: [(&str, Toward); 34] = [
    ("斜前上方", Toward::Abs(Dir(0, 1, 1))),
    ("斜前下方", Toward::Abs(Dir(0, -1, 1))),
    ("前上方", Toward::Abs(Dir(0, 1, 1))),
    ("前下方", Toward::Abs(Dir(0, -1, 1))),
    ("后上方", Toward::Abs(Dir(0, 1, -1))),
    ("后下方", Toward::Abs(Dir(0, -1, -1))),
    ("左上方", Toward::Abs(Dir(1, 1, 0))),
    ("右上方", Toward::Abs(Dir(-1, 1, 0))),
    ("左下方", Toward::Abs(Dir(1, -1, 0))),
    ("右下方", Toward::Abs(Dir(-1, -1, 0))),
    ("左前方", Toward::Abs(Dir(1, 0, 1))),
    ("右前方", Toward::Abs(Dir(-1, 0, 1))),
    ("斜上方", Toward::Abs(Dir(0, 1, 1))),
    ("斜下方", Toward::Abs(Dir(0, -1, 1))),
    ("斜前方", Toward::ForwardInward),
    ("斜后方", Toward::Abs(Dir(0, 0, -1))),
    ("上方", Toward::Abs(Dir::UP)),
    ("下方", Toward::Abs(Dir::DOWN)),
    ("前方", Toward::Abs(Dir::OUT)),
    ("后方", Toward::Abs(Dir::IN)),
    ("左侧", Toward::Abs(Dir::LEFT)),
    ("右侧", Toward::Abs(Dir::RIGHT)),
    ("两侧", Toward::OwnSide),
    ("外侧", Toward::OwnSide),
    ("一侧", Toward::OwnSide),
    ("侧方", Toward::OwnSide),
    ("中间", Toward::Midline),
    ("内侧", Toward::Midline),
    ("对方", Toward::Abs(Dir::OUT)),
    ("前", Toward::Abs(Dir::OUT)),
    ("后", Toward::Abs(Dir::IN)),
    ("上", Toward::Abs(Dir::UP)),
    ("下", Toward::Abs(Dir::DOWN)),
    ("内", Toward::Abs(Dir::IN)),
];
/// The single-character directions that are not above (they would shadow 左侧 etc. if first).
const DIRECTIONS_SHORT: [(&str, Toward); 3] = [
    ("外", Toward::Abs(Dir::OUT)),
    ("左", Toward::Abs(Dir::LEFT)),
    ("右", Toward::Abs(Dir::RIGHT)),
];

/// Places on the body, longest first; `side` words (左/右) before them are read and dropped (the
/// dominant hand's side is the default, the other side an approximation).
const BODY_PLACES: [(&str, &str); 70] = [
    ("头顶上方", "head-top"),
    ("头前上方", "neutral-high"),
    ("头部一侧", "ear"),
    ("头顶", "head-top"),
    ("头侧", "ear"),
    ("头前", "neutral-high"),
    ("头部", "forehead"),
    ("前额", "forehead"),
    ("额头", "forehead"),
    ("额部", "forehead"),
    ("额前", "forehead"),
    ("太阳穴", "forehead"),
    ("眉心", "forehead"),
    ("眉间", "forehead"),
    ("眉毛", "eyes"),
    ("眉", "eyes"),
    ("眼睛", "eyes"),
    ("眼部", "eyes"),
    ("眼角", "eyes"),
    ("眼前", "eyes"),
    ("眼", "eyes"),
    ("鼻尖", "nose"),
    ("鼻翼", "nose"),
    ("鼻孔", "nose"),
    ("鼻子", "nose"),
    ("鼻部", "nose"),
    ("鼻梁", "nose"),
    ("鼻", "nose"),
    ("嘴角", "mouth"),
    ("嘴部", "mouth"),
    ("嘴边", "mouth"),
    ("嘴唇", "mouth"),
    ("唇部", "mouth"),
    ("嘴", "mouth"),
    ("口部", "mouth"),
    ("唇", "mouth"),
    ("颏部", "chin"),
    ("下颏", "chin"),
    ("下巴", "chin"),
    ("颏", "chin"),
    ("脸颊", "cheek"),
    ("面颊", "cheek"),
    ("腮部", "cheek"),
    ("腮", "cheek"),
    ("脸部", "cheek"),
    ("面部", "cheek"),
    ("脸", "cheek"),
    ("耳垂", "earlobe"),
    ("耳朵", "ear"),
    ("耳部", "ear"),
    ("耳边", "ear"),
    ("耳", "ear"),
    ("颈部", "neck"),
    ("脖子", "neck"),
    ("咽喉部", "neck"),
    ("咽喉", "neck"),
    ("喉部", "neck"),
    ("颈", "neck"),
    ("肩部", "shoulder"),
    ("肩膀", "shoulder"),
    ("肩", "shoulder"),
    ("胸部", "chest"),
    ("胸口", "chest"),
    ("心口", "chest"),
    ("心脏", "chest"),
    ("胸前", "neutral"),
    ("腹部", "belly"),
    ("腹前", "neutral-low"),
    ("肚子", "belly"),
    ("腰部", "side"),
];
const BODY_PLACES_MORE: [(&str, &str); 8] = [
    ("腰", "side"),
    ("胸", "chest"),
    ("腹", "belly"),
    ("身前", "neutral"),
    ("身体一侧", "side"),
    ("身旁", "side"),
    ("身体前", "neutral"),
    ("面前", "neutral-high"),
];

/// Points of the other (left) hand, after 左手 / 左拳.
const OTHER_HAND: [(&str, &str); 27] = [
    ("掌心", "other-palm"),
    ("手心", "other-palm"),
    ("掌面", "other-palm"),
    ("手掌", "other-palm"),
    ("掌", "other-palm"),
    ("手背", "other-back"),
    ("背", "other-back"),
    ("指尖", "other-tips"),
    ("四指", "other-fingers"),
    ("手指", "other-fingers"),
    ("食、中指", "other-fingers"),
    ("指背", "other-fingers"),
    ("拇指背", "other-thumb"),
    ("拇指尖", "other-thumb"),
    ("拇指", "other-thumb"),
    ("虎口", "other-thumb"),
    ("食指尖", "other-index"),
    ("食指根部", "other-index"),
    ("食指背", "other-index"),
    ("食指", "other-index"),
    ("小指", "other-tips"),
    ("手腕", "other-wrist"),
    ("腕部", "other-wrist"),
    ("腕", "other-wrist"),
    ("脉门", "other-wrist"),
    ("小臂", "other-wrist"),
    ("前臂", "other-wrist"),
];

/// Verbs before a place that put the hand on it (touching).
const TOUCH_VERBS: [&str; 21] = [
    "贴于", "贴在", "贴向", "抵于", "抵在", "抵住", "按于", "按在", "靠于", "触于", "捂于", "放于",
    "搭于", "搭在", "顶在", "顶于", "贴", "抵", "按", "捂", "触",
];
/// Verbs before a place that put the hand at it (near).
const AT_VERBS: [&str; 10] = [
    "置于", "放在", "位于", "停于", "悬于", "在", "于", "靠近", "对着", "对准",
];

/// Face expressions 面露…的表情 names, mapped on the generator's.
const FACES: [(&str, &str); 36] = [
    ("思考", "thinking"),
    ("思索", "thinking"),
    ("沉思", "thinking"),
    ("回忆", "thinking"),
    ("疑问", "brows-up"),
    ("疑惑", "brows-up"),
    ("询问", "brows-up"),
    ("惊讶", "wide-eyes"),
    ("吃惊", "wide-eyes"),
    ("惊奇", "wide-eyes"),
    ("惊恐", "wide-eyes"),
    ("害怕", "wide-eyes"),
    ("恐惧", "wide-eyes"),
    ("难受", "sad"),
    ("痛苦", "sad"),
    ("悲伤", "sad"),
    ("伤心", "sad"),
    ("难过", "sad"),
    ("为难", "sad"),
    ("失望", "sad"),
    ("遗憾", "sad"),
    ("委屈", "sad"),
    ("高兴", "smile"),
    ("喜悦", "smile"),
    ("愉快", "smile"),
    ("开心", "smile"),
    ("满意", "smile"),
    ("赞赏", "smile"),
    ("喜爱", "smile"),
    ("怜爱", "smile"),
    ("生气", "frown"),
    ("愤怒", "frown"),
    ("厌恶", "frown"),
    ("不满", "frown"),
    ("否定", "frown"),
    ("严肃", "brows-down"),
];

/// Counts: 一下, 两下, 几下, 两圈…
const COUNTS: [(&str, u32); 16] = [
    ("一下", 1),
    ("两下", 2),
    ("二下", 2),
    ("三下", 3),
    ("几下", 3),
    ("数下", 3),
    ("多下", 3),
    ("一次", 1),
    ("两次", 2),
    ("几次", 3),
    ("一圈", 1),
    ("两圈", 2),
    ("三圈", 3),
    ("几圈", 2),
    ("半圈", 1),
    ("一周", 1),
];

/// Verbs of a movement along a direction ("向前移动", "向下一指").
const MOVE_VERBS: [&str; 53] = [
    "移动", "移向", "移至", "移到", "移", "伸出", "伸去", "伸", "划动", "划出", "划向", "划至",
    "划", "拨动", "挥动", "挥", "甩动", "甩出", "甩", "推出", "推动", "推", "拉开", "拉动", "拉",
    "滑动", "滑", "抬起", "抬", "一抬", "一按", "按动", "按", "一指", "指", "一顿", "顿", "一拉",
    "一推", "一甩", "一挥", "伸动", "压", "下压", "微移", "微动", "动", "转动", "转", "捋", "抹",
    "擦", "扔",
];

/// Tapping verbs (onto the place, or the other hand).
const TAP_VERBS: [&str; 18] = [
    "点动", "点", "碰", "敲", "拍", "弹", "戳", "捅", "叩", "磕", "蹭", "摸", "抚摸", "揉", "刮",
    "砸", "捶", "击",
];

/// A cursor over one clause.
struct Cur<'a> {
    s: &'a str,
    pos: usize,
}

impl<'a> Cur<'a> {
    fn rest(&self) -> &'a str {
        &self.s[self.pos..]
    }
    fn done(&self) -> bool {
        self.pos >= self.s.len()
    }
    fn eat(&mut self, lit: &str) -> bool {
        if self.rest().starts_with(lit) {
            self.pos += lit.len();
            true
        } else {
            false
        }
    }
    /// The longest of `table`'s phrases the rest starts with.
    fn eat_table<T: Copy>(&mut self, table: &[(&str, T)]) -> Option<T> {
        let rest = self.rest();
        let best = table
            .iter()
            .filter(|(p, _)| rest.starts_with(p))
            .max_by_key(|(p, _)| p.len())?;
        self.pos += best.0.len();
        Some(best.1)
    }
    fn eat_word(&mut self, words: &[&str]) -> Option<&'a str> {
        let rest = self.rest();
        let best = words
            .iter()
            .filter(|w| rest.starts_with(*w))
            .max_by_key(|w| w.len())?;
        let s = &rest[..best.len()];
        self.pos += best.len();
        Some(s)
    }
}

/// A direction word at the cursor (`斜`, `方` around it are read too).
fn direction(c: &mut Cur) -> Option<Toward> {
    let save = c.pos;
    let slant = c.eat("斜");
    let d = c
        .eat_table(&DIRECTIONS)
        .or_else(|| c.eat_table(&DIRECTIONS_SHORT));
    let Some(mut d) = d else {
        c.pos = save;
        return None;
    };
    c.eat("方");
    c.eat("面");
    if slant {
        // 斜向下: down and forward.
        if let Toward::Abs(a) = d {
            if a.2 == 0 {
                d = Toward::Abs(a.add(Dir::OUT));
            }
        }
    }
    Some(d)
}

/// A place on the body or on the other hand at the cursor.
fn place(c: &mut Cur) -> Option<&'static str> {
    let save = c.pos;
    // The other hand: 左手掌心, 左手背, 左拳, 右手 (as written for a left-handed base: rare).
    if c.eat("左手") || c.eat("左拳") || c.eat("另一手") {
        c.eat("的");
        if let Some(p) = c.eat_table(&OTHER_HAND) {
            c.eat("上");
            return Some(p);
        }
        return Some("other-palm");
    }
    c.eat("自己的");
    let _side = c.eat("左") || c.eat("右") || c.eat("两侧") || c.eat("一侧");
    if let Some(p) = c
        .eat_table(&BODY_PLACES)
        .or_else(|| c.eat_table(&BODY_PLACES_MORE))
    {
        // 前额一侧, 嘴前, 胸部前: in front of / beside the place.
        let _ = c.eat("两侧")
            || c.eat("一侧")
            || c.eat("前方")
            || c.eat("前")
            || c.eat("旁")
            || c.eat("处")
            || c.eat("上方")
            || c.eat("上")
            || c.eat("下方")
            || c.eat("下")
            || c.eat("边")
            || c.eat("外");
        return Some(p);
    }
    c.pos = save;
    None
}

/// The count after a verb (一下, 两下, 几下), if any.
fn count(c: &mut Cur) -> Option<u32> {
    c.eat_table(&COUNTS)
}

/// Explanations and notes: what follows is not signed.
const NOTE_STARTS: [&str; 40] = [
    "表示",
    "如",
    "仿",
    "模仿",
    "象征",
    "意为",
    "意指",
    "寓意",
    "比喻",
    "借代",
    "引申",
    "即",
    "示意",
    "形容",
    "犹如",
    "好像",
    "似",
    "像",
    "代表",
    "取",
    "以示",
    "也用于",
    "也可",
    "可根据",
    "此为",
    "指",
    "意思",
    "喻",
    "形似",
    "表达",
    "用于",
    "是",
    "一般",
    "通常",
    "注意",
    "手语",
    "其他",
    "其余",
    "字形",
    "“",
];

/// Reads one clause (no `，` in it) as facts; returns the facts and what was left unread (empty
/// when the clause was read whole).
pub fn read_clause(text: &str) -> (Vec<Fact>, String) {
    let text = text.trim();
    let mut facts = Vec::new();
    if text.is_empty() {
        return (facts, String::new());
    }
    // A note clause is read as a whole.
    if NOTE_STARTS
        .iter()
        .any(|n| text.starts_with(n) && !text.starts_with("指尖"))
        || text.ends_with('状')
        || text.ends_with("的样子")
        || text.ends_with("的动作")
        || text.ends_with("之意")
        || text.ends_with("的意思")
        || text.ends_with("字形")
        || text.ends_with("的形状")
    {
        facts.push(Fact::Note);
        return (facts, String::new());
    }
    let mut c = Cur { s: text, pos: 0 };
    let mut stuck = 0;
    while !c.done() {
        let before = c.pos;
        read_step(&mut c, &mut facts);
        if c.pos == before {
            // Skip connecting words the readers do not need; stop at the first unknown.
            if c.eat_word(&[
                "然后", "再", "先", "并", "同时", "随后", "接着", "后", "又", "边", "一边", "且",
                "着", "地", "的", "从而", "均", "都", "各", "轻轻", "轻", "用力", "稍", "微",
                "快速", "迅速", "缓慢", "慢慢", "连续", "反复", "依次", "分别", "一齐", "也", "而",
                "或", "和", "与", "即可", "向", "朝", "往", "成", "至", "处",
            ])
            .is_none()
            {
                stuck += 1;
                break;
            }
        }
    }
    let rest = if stuck > 0 {
        c.rest().to_string()
    } else {
        String::new()
    };
    (facts, rest)
}

/// One phrase at the cursor, if any reader knows it.
fn read_step(c: &mut Cur, facts: &mut Vec<Fact>) {
    let save = c.pos;
    // The hand.
    if let Some(w) = c.eat_table(&[
        ("一手（或双手）", Who::One),
        ("一手", Who::One),
        ("右手", Who::Right),
        ("左手", Who::Left),
        ("双手", Who::Both),
        ("两手", Who::Both),
        ("右拳", Who::Right),
        ("左拳", Who::Left),
        ("双拳", Who::Both),
    ]) {
        // 左手掌心 as a place is the other hand's point, not the subject: only at a clause's start
        // or after a connector does 左手 name the hand.
        if w == Who::Left && !facts.is_empty() {
            c.pos = save;
        } else {
            facts.push(Fact::Subject(w));
            if matches!(c.s[save..c.pos].chars().nth(1), Some('拳')) {
                facts.push(Fact::Shape("fist"));
            }
            return;
        }
    }
    if c.eat("打手指字母“") {
        let rest = c.rest();
        if let Some(end) = rest.find('”') {
            let letter = &rest[..end];
            if let Some(&(_, shape)) = LETTER_SHAPES.iter().find(|(l, _)| *l == letter) {
                c.pos += end + '”'.len_utf8();
                c.eat("的指式");
                c.eat("指式");
                facts.push(Fact::Shape(shape));
                return;
            }
        }
        c.pos = save;
    }
    if let Some(shape) = c.eat_table(&SHAPES) {
        facts.push(Fact::Shape(shape));
        return;
    }
    // A finger and its form: 食指直立, 食指横伸, 拇指尖…(a facing, below) is not a shape.
    {
        let at = c.pos;
        if let Some(shape) = c.eat_table(&FINGER_SUBJECTS) {
            if let Some(form) = c.eat_table(&FORMS) {
                facts.push(Fact::Shape(shape));
                facts.push(Fact::Form(form));
                return;
            }
            c.pos = at;
        }
    }
    if let Some(form) = c.eat_table(&FORMS) {
        facts.push(Fact::Form(form));
        return;
    }
    // Facings: 掌心向下, 指尖朝前上方, 虎口朝内, 手背向外.
    {
        let at = c.pos;
        let facet = c.eat_table(&[
            ("掌心", Facet::Palm),
            ("手心", Facet::Palm),
            ("掌面", Facet::Palm),
            ("拳心", Facet::Palm),
            ("指面", Facet::Palm),
            ("手背", Facet::Back),
            ("掌背", Facet::Back),
            ("拳背", Facet::Back),
            ("中节指指背", Facet::Back),
            ("指背", Facet::Back),
            ("指尖", Facet::Tips),
            ("食指尖", Facet::Tips),
            ("中指尖", Facet::Tips),
            ("拇指尖", Facet::Tips),
            ("小指尖", Facet::Tips),
            ("指端", Facet::Tips),
            ("拳面", Facet::Tips),
            ("虎口", Facet::Web),
            ("拳眼", Facet::Web),
        ]);
        if let Some(facet) = facet {
            c.eat("均");
            c.eat("都");
            if c.eat("向") || c.eat("朝") || c.eat("斜向") {
                if let Some(d) = direction(c) {
                    facts.push(Fact::Facing(facet, d));
                    return;
                }
            }
            // Pairs: 掌心相对, 指尖相对…
            let pair = match facet {
                Facet::Palm => c.eat_table(&[
                    ("左右相对", Pair::PalmsFacing),
                    ("上下相对", Pair::PalmsUpDown),
                    ("前后相对", Pair::PalmsFacing),
                    ("相对", Pair::PalmsFacing),
                    ("相贴", Pair::PalmsTogether),
                    ("相合", Pair::PalmsTogether),
                ]),
                Facet::Back => {
                    c.eat_table(&[("相对", Pair::BacksFacing), ("相贴", Pair::BacksFacing)])
                }
                Facet::Tips => c.eat_table(&[
                    ("左右相对", Pair::TipsFacing),
                    ("上下相对", Pair::TipsFacing),
                    ("相对", Pair::TipsFacing),
                    ("相抵", Pair::TipsTouching),
                    ("相触", Pair::TipsTouching),
                    ("相接", Pair::TipsTouching),
                    ("相碰", Pair::TipsTouching),
                    ("相挨", Pair::TipsTouching),
                ]),
                Facet::Web => c.eat_table(&[("相对", Pair::WebsFacing)]),
            };
            if let Some(p) = pair {
                facts.push(Fact::Pair(p));
                return;
            }
            // 拇指尖抵于…, 指尖贴于…: the facet is the contact; the place reader follows.
            if facet == Facet::Tips {
                return;
            }
            if facet == Facet::Palm || facet == Facet::Back {
                return;
            }
            c.pos = at;
        }
    }
    if let Some(p) = c.eat_table(&[
        ("一上一下", Pair::RightAbove),
        ("一高一低", Pair::RightAbove),
        ("一前一后", Pair::RightInFront),
        ("交叉相搭", Pair::Crossed),
        ("交叉相叠", Pair::Crossed),
        ("交叉", Pair::Crossed),
        ("相搭", Pair::Crossed),
        ("相叠", Pair::Crossed),
        ("合十", Pair::PalmsTogether),
        ("互碰", Pair::Meet),
        ("相碰", Pair::Meet),
        ("相挨", Pair::Meet),
        ("相贴", Pair::Meet),
        ("相抵", Pair::Meet),
        ("相触", Pair::Meet),
        ("靠拢", Pair::Meet),
        ("并排", Pair::Meet),
        ("前后相挨", Pair::Meet),
        ("相握", Pair::Meet),
        ("相勾", Pair::Meet),
        ("相互勾住", Pair::Meet),
    ]) {
        facts.push(Fact::Pair(p));
        count(c).map(|n| facts.push(Fact::Repeat(n)));
        return;
    }
    if c.eat("搭成“") {
        let rest = c.rest();
        if let Some(end) = rest.find('”') {
            let shape = &rest[..end];
            c.pos += end + '”'.len_utf8();
            c.eat("字");
            c.eat("形");
            facts.push(Fact::Compose(composed(shape)));
            return;
        }
        c.pos = save;
    }
    // Still.
    if c.eat("不动")
        || c.eat("在下不动")
        || c.eat("在前不动")
        || c.eat("在上不动")
        || c.eat("在后不动")
    {
        facts.push(Fact::Still);
        return;
    }
    if c.eat_word(&["在上", "在下", "在前", "在后"]).is_some() {
        return;
    }
    // Face, head, mouth.
    if c.eat("面露") || c.eat("面带") || c.eat("脸露") || c.eat("露出") {
        let rest = c.rest();
        if let Some(&(word, face)) = FACES.iter().find(|(w, _)| rest.starts_with(w)) {
            c.pos += word.len();
            c.eat("的");
            c.eat("表情");
            c.eat("神情");
            facts.push(Fact::Face(face));
            return;
        }
        if c.eat("笑容") || c.eat("微笑") || c.eat("笑意") {
            facts.push(Fact::Face("smile"));
            return;
        }
        // Another expression: the face is read, not made.
        if let Some(end) = c.rest().find("表情") {
            c.pos += end + "表情".len();
            facts.push(Fact::Note);
            return;
        }
        c.pos = save;
    }
    if let Some(head) = c.eat_table(&[
        ("头微低", "forward"),
        ("头稍低", "forward"),
        ("低头", "forward"),
        ("头向前倾", "forward"),
        ("头微偏", "tilt"),
        ("头偏向一侧", "tilt"),
        ("头歪向一侧", "tilt"),
        ("头歪", "tilt"),
        ("头偏", "tilt"),
        ("头微侧", "tilt"),
        ("头转正", "tilt"),
        ("头同时微点两下", "nod"),
        ("头同时微点一下", "nod"),
        ("头微点", "nod"),
        ("点头", "nod"),
        ("头随之点动", "nod"),
        ("摇头", "shake"),
        ("头左右摇晃", "shake"),
        ("头左右摇动", "shake"),
        ("头后仰", "back"),
        ("仰头", "back"),
        ("抬头", "back"),
        ("头微抬", "back"),
    ]) {
        // 头转正 (the head comes back upright) ends a tilt: the part already tilts.
        if head != "tilt" || !c.s[save..c.pos].contains("转正") {
            facts.push(Fact::Head(head));
        } else {
            facts.push(Fact::Note);
        }
        count(c);
        return;
    }
    if let Some(mouth) = c.eat_table(&[
        ("口张开", "open"),
        ("嘴张开", "open"),
        ("张嘴", "open"),
        ("张口", "open"),
        ("嘴嘬起", "pursed"),
        ("嘬嘴", "pursed"),
        ("撮嘴", "pursed"),
        ("噘嘴", "pursed"),
        ("鼓腮", "puffed"),
        ("腮部鼓起", "puffed"),
        ("闭嘴", "closed"),
        ("抿嘴", "closed"),
        ("嘴闭拢", "closed"),
        ("伸舌", "tongue"),
        ("吐舌", "tongue"),
        ("口型", "o"),
    ]) {
        facts.push(Fact::Mouth(mouth));
        return;
    }
    if c.eat_word(&[
        "身体随之",
        "身体",
        "眼睛注视",
        "眼看",
        "目视",
        "眼睛看",
        "头随之",
    ])
    .is_some()
    {
        // What the body or the eyes do alongside: read, not made.
        c.pos = c.s.len();
        facts.push(Fact::Note);
        return;
    }
    // Changes of the hand's shape.
    if let Some(shape) = c.eat_table(&[
        ("撮合", "bunch"),
        ("收拢", "bunch"),
        ("捏合", "pinch"),
        ("张开五指", "finger2345"),
        ("五指张开", "finger2345"),
        ("张开", "finger2345"),
        ("握拳", "fist"),
        ("并拢", "flat"),
        ("伸直", "flat"),
        ("变为手平伸", "flat"),
        ("变为五指张开", "finger2345"),
        ("变为握拳", "fist"),
        ("手平伸", "flat"),
        ("伸出食、中指", "finger23spread"),
        ("伸出食指", "finger2"),
        ("伸出拇指", "thumb-out"),
        ("伸出小指", "finger5"),
        ("伸出拇、小指", "thumb-pinky"),
        ("伸开", "finger2345"),
        ("散开", "finger2345"),
    ]) {
        facts.push(Fact::ToShape(shape));
        count(c).map(|n| facts.push(Fact::Repeat(n)));
        return;
    }
    if let Some(flex) = c.eat_table(&[
        ("一张一合", "bunch"),
        ("开合", "bunch"),
        ("张合", "bunch"),
        ("捏动", "pinch"),
        ("弯动", "bend"),
        ("屈动", "bend"),
        ("弯曲", "bend"),
        ("勾动", "bend"),
        ("抓动", "bend"),
    ]) {
        facts.push(Fact::Flex(flex));
        count(c).map(|n| facts.push(Fact::Repeat(n)));
        return;
    }
    if c.eat_word(&[
        "互捻",
        "捻动",
        "捻",
        "抖动手指",
        "手指抖动",
        "交替点动",
        "交替抖动",
        "颤动",
    ])
    .is_some()
    {
        facts.push(Fact::Wiggle);
        count(c).map(|n| facts.push(Fact::Repeat(n)));
        return;
    }
    if c.eat_word(&[
        "翻转",
        "翻动",
        "转腕",
        "翻腕",
        "手腕转动",
        "转动手腕",
        "腕部转动",
    ])
    .is_some()
    {
        facts.push(Fact::Turn);
        count(c).map(|n| facts.push(Fact::Repeat(n)));
        return;
    }
    if c.eat("同时") || c.eat("一起") || c.eat("一齐") {
        facts.push(Fact::Together);
        return;
    }
    if c.eat("交替") || c.eat("轮流") {
        facts.push(Fact::Alternating);
        return;
    }
    // To and fro: 左右晃动几下, 上下移动, 前后转动两下.
    if let Some(axis) = c.eat_table(&[
        ("左右", Dir::LEFT),
        ("上下", Dir::UP),
        ("前后", Dir::OUT),
        ("来回", Dir::LEFT),
    ]) {
        if c.eat("交替") {
            facts.push(Fact::Alternating);
        }
        if c.eat_word(&[
            "晃动", "摆动", "移动", "抖动", "颤动", "摇动", "扇动", "挥动", "拉动", "动", "摇",
            "晃", "移", "划动", "搓动", "搓", "拨动", "甩动", "微动",
        ])
        .is_some()
        {
            facts.push(Fact::Move(Motion::Shake(axis)));
            count(c).map(|n| facts.push(Fact::Repeat(n)));
            return;
        }
        if c.eat("转动") || c.eat("转") {
            facts.push(Fact::Move(Motion::Circle(
                if axis == Dir::OUT {
                    Dir::LEFT
                } else {
                    Dir::OUT
                },
                Extent::Small,
            )));
            count(c).map(|n| facts.push(Fact::Repeat(n)));
            return;
        }
        c.pos = save;
    }
    // Circles: 顺时针平行转动一圈, 转动两圈, 绕圈.
    {
        let at = c.pos;
        let clockwise = if c.eat("顺时针") {
            Some(true)
        } else if c.eat("逆时针") {
            Some(false)
        } else {
            None
        };
        let level = c.eat("平行") || c.eat("水平");
        let _vertical = c.eat("垂直") || c.eat("立圆");
        let half = c.rest().contains("半圈");
        if c.eat("转动")
            || c.eat("绕动")
            || c.eat("绕圈")
            || c.eat("转圈")
            || c.eat("划圈")
            || c.eat("绕")
            || (clockwise.is_some() && (c.eat("转") || c.eat("划")))
        {
            // Seen from above for level circles (axis up or down), from the front otherwise.
            let cw = clockwise.unwrap_or(true);
            let axis = match (level, cw) {
                (true, true) => Dir::DOWN,
                (true, false) => Dir::UP,
                (false, true) => Dir::IN,
                (false, false) => Dir::OUT,
            };
            c.eat("一周");
            let n = count(c);
            if half {
                facts.push(Fact::Move(Motion::Arc(Toward::Midline, Extent::Medium)));
            } else {
                facts.push(Fact::Move(Motion::Circle(axis, Extent::Small)));
                if let Some(n) = n {
                    facts.push(Fact::Repeat(n));
                }
            }
            return;
        }
        c.pos = at;
    }
    // From … to …: 从上向下移动, 从两侧向中间移动, 从左手腕处向后移动, 自右嘴角划向….
    if c.eat("从") || c.eat("自") || c.eat("由") {
        let from_place = place(c);
        let from_dir = if from_place.is_none() {
            direction(c)
        } else {
            None
        };
        if from_place.is_none() && from_dir.is_none() {
            c.pos = save;
        } else {
            c.eat("处");
            c.eat("开始");
            if let Some(p) = from_place {
                facts.push(Fact::Place {
                    place: p,
                    touch: p.starts_with("other-"),
                });
            }
            if c.eat("向")
                || c.eat("到")
                || c.eat("至")
                || c.eat("往")
                || c.eat("移向")
                || c.eat("移至")
                || c.eat("划向")
                || c.eat("划至")
                || c.eat("移到")
                || c.eat("朝")
            {
                if let Some(p) = place(c) {
                    facts.push(Fact::EndPlace {
                        place: p,
                        touch: true,
                    });
                } else if let Some(to) = direction(c) {
                    let arc = c.eat("做弧形") || c.eat("弧形");
                    facts.push(Fact::Move(if arc {
                        Motion::Arc(to, Extent::Medium)
                    } else {
                        Motion::Straight(to, Extent::Medium)
                    }));
                    if c.eat_word(&[
                        "移至", "移到", "划至", "划到", "移向", "划向", "伸向", "贴向",
                    ])
                    .is_some()
                    {
                        if let Some(p) = place(c) {
                            facts.push(Fact::EndPlace {
                                place: p,
                                touch: true,
                            });
                        }
                    }
                } else if let Some(from) = from_dir {
                    // 从上向… with an unreadable end: the start's opposite.
                    facts.push(Fact::Move(Motion::Straight(opposite(from), Extent::Medium)));
                }
            } else if let Some(from) = from_dir {
                facts.push(Fact::Move(Motion::Straight(opposite(from), Extent::Medium)));
            }
            let _ = c.eat_word(&MOVE_VERBS);
            count(c).map(|n| facts.push(Fact::Repeat(n)));
            return;
        }
    }
    // Toward a direction with a verb: 向前移动, 向下一顿, 向前做弧形移动, 向左手移动.
    if c.eat("向") || c.eat("朝") || c.eat("往") {
        if let Some(p) = place(c) {
            c.eat("方向");
            let _ = c.eat_word(&MOVE_VERBS);
            facts.push(Fact::EndPlace {
                place: p,
                touch: true,
            });
            count(c).map(|n| facts.push(Fact::Repeat(n)));
            return;
        }
        if let Some(d) = direction(c) {
            let arc = c.eat("做弧形") || c.eat("呈弧形") || c.eat("弧形");
            let small = c.eat("微") || c.eat("稍") || c.eat("轻");
            let verb = c.eat_word(&MOVE_VERBS);
            let big = c.rest().contains("幅度要大") || c.rest().contains("大幅度");
            let extent = if big {
                Extent::Large
            } else if small
                || matches!(
                    verb,
                    Some("一顿" | "顿" | "一指" | "指" | "一按" | "一抬" | "压")
                )
            {
                Extent::Small
            } else {
                Extent::Medium
            };
            if verb.is_some() || arc {
                facts.push(Fact::Move(if arc {
                    Motion::Arc(d, extent)
                } else {
                    Motion::Straight(d, extent)
                }));
                if c.eat("一顿一顿") {
                    facts.push(Fact::Repeat(2));
                }
                let _ = c.eat_word(&MOVE_VERBS);
                count(c).map(|n| facts.push(Fact::Repeat(n)));
                if matches!(verb, Some("移至" | "移到" | "划至" | "移向" | "划向")) {
                    if let Some(p) = place(c) {
                        facts.push(Fact::EndPlace {
                            place: p,
                            touch: true,
                        });
                    }
                }
                return;
            }
            // A facing without its facet ("向下" after a form): read as the hand's direction of
            // movement when nothing else follows.
            facts.push(Fact::Move(Motion::Straight(d, Extent::Small)));
            return;
        }
        c.pos = save;
    }
    // Places with a verb: 置于前额, 贴于胸部, 抵于太阳穴, 移至左手掌心.
    if let Some(verb) = c.eat_word(&TOUCH_VERBS).or_else(|| c.eat_word(&AT_VERBS)) {
        if let Some(p) = place(c) {
            let touch = TOUCH_VERBS.contains(&verb) || p.starts_with("other-");
            facts.push(Fact::Place { place: p, touch });
            return;
        }
        c.pos = save;
    }
    if let Some(verb) = c.eat_word(&[
        "移至",
        "移到",
        "划至",
        "划到",
        "移向",
        "划向",
        "伸向",
        "贴向",
        "移动到",
    ]) {
        let _ = verb;
        if let Some(p) = place(c) {
            facts.push(Fact::EndPlace {
                place: p,
                touch: true,
            });
            return;
        }
        c.pos = save;
    }
    // Taps: 点两下太阳穴, 碰一下左手拇指, 拍一下胸部, 敲一下左手食指.
    if let Some(_verb) = c.eat_word(&TAP_VERBS) {
        let n = count(c);
        let p = place(c);
        let n = n.or_else(|| count(c));
        if n.is_some() || p.is_some() {
            facts.push(Fact::Move(Motion::Tap));
            if let Some(p) = p {
                facts.push(Fact::Place {
                    place: p,
                    touch: true,
                });
            }
            facts.push(Fact::Repeat(n.unwrap_or(1)));
            return;
        }
        c.pos = save;
    }
    // 指一下自己, 指向对方, 指向侧方第三者.
    if c.eat("指一下") || c.eat("指向") || c.eat("一指") || c.eat("指着") {
        if c.eat("自己") || c.eat("胸部") {
            facts.push(Fact::Place {
                place: "chest",
                touch: false,
            });
            facts.push(Fact::Move(Motion::Tap));
        } else if let Some(d) = direction(c) {
            facts.push(Fact::Move(Motion::Straight(d, Extent::Small)));
        } else if let Some(p) = place(c) {
            facts.push(Fact::Place {
                place: p,
                touch: false,
            });
            facts.push(Fact::Move(Motion::Tap));
        } else {
            facts.push(Fact::Move(Motion::Straight(
                Toward::Abs(Dir::OUT),
                Extent::Small,
            )));
        }
        // 侧方第三者, 对方: who is pointed at.
        c.eat_word(&["第三者", "对方", "某处", "某人", "他人", "别人", "远处"]);
        return;
    }
    // A bare place (胸前, 嘴部…) at a clause's end: where the hand is.
    if let Some(p) = place(c) {
        c.eat("前");
        facts.push(Fact::Place {
            place: p,
            touch: false,
        });
        return;
    }
    // A bare verb with a count: 点动两下, 晃动几下, 抖动几下, 一顿.
    if let Some(v) = c.eat_word(&[
        "晃动",
        "摆动",
        "抖动",
        "摇动",
        "颤动",
        "一顿一顿",
        "一顿",
        "顿",
        "点动",
        "移动",
        "伸出",
        "振动",
        "动",
    ]) {
        match v {
            "抖动" | "颤动" | "振动" => facts.push(Fact::Wiggle),
            "点动" => facts.push(Fact::Move(Motion::Tap)),
            "一顿一顿" => {
                facts.push(Fact::Move(Motion::Straight(
                    Toward::Abs(Dir::DOWN),
                    Extent::Small,
                )));
                facts.push(Fact::Repeat(2));
            }
            "一顿" | "顿" => facts.push(Fact::Move(Motion::Straight(
                Toward::Abs(Dir::DOWN),
                Extent::Small,
            ))),
            "伸出" => facts.push(Fact::Move(Motion::Straight(
                Toward::Abs(Dir::OUT),
                Extent::Medium,
            ))),
            _ => facts.push(Fact::Move(Motion::Shake(Dir::LEFT))),
        }
        count(c).map(|n| facts.push(Fact::Repeat(n)));
        return;
    }
    if let Some(n) = count(c) {
        facts.push(Fact::Repeat(n));
    }
}

fn opposite(t: Toward) -> Toward {
    match t {
        Toward::Abs(d) => Toward::Abs(d.neg()),
        Toward::OwnSide => Toward::Midline,
        Toward::Midline => Toward::OwnSide,
        Toward::ForwardInward => Toward::Abs(Dir::IN),
    }
}

/// The shapes two hands compose (搭成“…”形), by the character; anything else is an unnamed
/// composition.
fn composed(shape: &str) -> &'static str {
    match shape {
        "∧" | "人" | "入" | "八" | "个" => "roof",
        "十" | "十字" | "乂" | "×" | "X" => "cross",
        "∨" | "V" => "vee",
        "工" | "T" | "丁" | "上" | "土" | "井" | "口" | "田" | "日" | "目" | "山" | "川" => {
            "cross"
        }
        _ => "other",
    }
}

/// Removes what the book says besides how the sign is made: bracketed alternatives and notes
/// （或…）（也…）, and sentences of use (也用于…, 也可以…) to the end of their sentence.
pub fn strip_alternatives(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut depth = 0;
    for ch in text.chars() {
        match ch {
            '（' | '(' => depth += 1,
            '）' | ')' => depth = (depth - 1).max(0),
            _ if depth == 0 => out.push(ch),
            _ => {}
        }
    }
    // Sentences of use or alternatives after a full stop or a semicolon.
    let mut kept = String::with_capacity(out.len());
    for sentence in out.split_inclusive(['。', '；']) {
        let s = sentence.trim_start();
        if s.starts_with("也用于")
            || s.starts_with("也可以")
            || s.starts_with("也可")
            || s.starts_with("可根据")
        {
            continue;
        }
        kept.push_str(sentence);
    }
    kept
}

/// A clause of a part as read.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadClause {
    /// The clause as the book writes it (not to be written anywhere but the terminal).
    pub text: String,
    pub facts: Vec<Fact>,
    /// What no reader consumed: empty when the clause was read whole.
    pub unread: String,
    /// The clause ends a sentence (`；` or `。` after it): the named hand's description ends.
    pub ends_sentence: bool,
}

/// Reads one part's text into its clauses.
pub fn read_part(text: &str) -> Vec<ReadClause> {
    let text = strip_alternatives(text);
    let mut clauses = Vec::new();
    let mut current = String::new();
    let push = |current: &mut String, ends: bool, clauses: &mut Vec<ReadClause>| {
        let t = current.trim().to_string();
        current.clear();
        if t.is_empty() {
            if ends {
                if let Some(last) = clauses.last_mut() {
                    last.ends_sentence = true;
                }
            }
            return;
        }
        let (facts, unread) = read_clause(&t);
        clauses.push(ReadClause {
            text: t,
            facts,
            unread,
            ends_sentence: ends,
        });
    };
    for ch in text.chars() {
        match ch {
            '，' | ',' => push(&mut current, false, &mut clauses),
            '；' | '。' | ';' | '：' => push(&mut current, true, &mut clauses),
            _ => current.push(ch),
        }
    }
    push(&mut current, true, &mut clauses);
    clauses
}

#[cfg(test)]
mod tests {
    use super::*;

    fn facts(text: &str) -> Vec<Fact> {
        let (f, rest) = read_clause(text);
        assert_eq!(rest, "", "{text}: unread");
        f
    }

    #[test]
    fn clauses_read_into_facts() {
        assert_eq!(
            facts("一手伸食指"),
            [Fact::Subject(Who::One), Fact::Shape("finger2")]
        );
        assert_eq!(
            facts("指尖朝前上方"),
            [Fact::Facing(Facet::Tips, Toward::Abs(Dir(0, 1, 1)))]
        );
        assert_eq!(
            facts("点两下太阳穴"),
            [
                Fact::Move(Motion::Tap),
                Fact::Place {
                    place: "forehead",
                    touch: true
                },
                Fact::Repeat(2)
            ]
        );
        assert_eq!(
            facts("左手横伸"),
            [Fact::Subject(Who::Left), Fact::Form(Form::Across)]
        );
        assert_eq!(
            facts("从上向下移至左手掌心"),
            [
                Fact::Move(Motion::Straight(Toward::Abs(Dir::DOWN), Extent::Medium)),
                Fact::EndPlace {
                    place: "other-palm",
                    touch: true
                }
            ]
        );
        assert_eq!(facts("面露思考的表情"), [Fact::Face("thinking")]);
        assert_eq!(facts("如执汤匙喝汤状"), [Fact::Note]);
        let (_, rest) = read_clause("双手作某种奇怪的动态");
        assert!(!rest.is_empty());
    }

    #[test]
    fn alternatives_and_uses_are_left_out() {
        assert_eq!(
            strip_alternatives("一手伸食指（或一手斜伸，掌心向上），指向对方。"),
            "一手伸食指，指向对方。"
        );
        assert_eq!(
            strip_alternatives("一手食指直立，掌心向外；也可以一手食指横伸，手背向外。"),
            "一手食指直立，掌心向外；"
        );
    }

    #[test]
    fn letter_shapes_are_the_default_letters() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/signs/csl.toml");
        let letters = crate::generate::load_signs(&path).unwrap();
        for (letter, shape) in LETTER_SHAPES {
            let (_, d) = letters.iter().find(|(g, _)| g == letter).expect(letter);
            assert_eq!(d.dominant.handshape, shape, "{letter}");
        }
    }
}
