//! Reading one part of a sign's 打法 (the national dictionary's written description of how a
//! sign is made) into [`Fact`]s: which hand, its handshape and form, where its palm, fingertips
//! and thumb web point, where it is, how it moves and how often, and what the face and head do.
//!
//! The text is cut into clauses at `，`, `；` and `。` (a `；` or `。` also ends what a named hand
//! was doing); bracketed alternatives （或…） and sentences of use (也用于…, 也可以…) are left
//! out. Each clause is read from its start by the readers of [`READERS`], each consuming a phrase
//! of the vocabulary the book uses; whatever no reader consumes is the clause's unread rest, so a
//! clause is read whole or marked. Explanations (表示…, 如…状, 仿…) are read as notes, and what
//! the book says that the description format has no field for (the eyes closing, the body
//! leaning, a character written in the air) is read as [`Fact::Unexpressed`], for the draft to
//! show as not expressed.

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

    /// The opposite direction.
    pub fn opposite(self) -> Dir {
        Dir(-self.0, -self.1, -self.2)
    }
    /// Mirrored across the midline (left ↔ right).
    pub fn mirror(self) -> Dir {
        Dir(-self.0, self.1, self.2)
    }
    /// Both directions at once (`OUT.and(LEFT)` = out-left), each axis kept within −1 … 1.
    pub fn and(self, o: Dir) -> Dir {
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
    /// 两侧 / 外侧 / 一侧 / 侧方 (and 两侧上方…): toward the hand's own side, plus the direction.
    Own(Dir),
    /// 中间 / 内侧 / 斜前方 (and 中间下方…): toward the midline, plus the direction.
    Mid(Dir),
    /// 向指尖方向: where the hand's fingers point.
    Fingers,
    /// 向外: away from the body where the hand is (forward before the body; to the hand's side
    /// beside the head, where 明天's index moves from the temple); as a direction alone,
    /// forward.
    Away,
}

impl Toward {
    /// 两侧: the hand's own side.
    pub const OWN_SIDE: Toward = Toward::Own(Dir::ZERO);
    /// 中间: toward the midline.
    pub const MIDLINE: Toward = Toward::Mid(Dir::ZERO);

    /// The direction for the hand on the right (`right`) or the left; for [`Toward::Fingers`],
    /// `tips` (the hand's fingers).
    pub fn for_hand(self, right: bool, tips: Dir) -> Dir {
        let side = if right { Dir::RIGHT } else { Dir::LEFT };
        match self {
            Toward::Abs(d) => d,
            Toward::Own(d) => side.and(d),
            Toward::Mid(d) => side.opposite().and(d),
            Toward::Fingers => tips,
            Toward::Away => Dir::OUT,
        }
    }
    /// The opposite direction (从上…: the movement goes the other way).
    pub fn opposite(self) -> Toward {
        match self {
            Toward::Abs(d) => Toward::Abs(d.opposite()),
            Toward::Own(d) => Toward::Mid(d.opposite()),
            Toward::Mid(d) => Toward::Own(d.opposite()),
            Toward::Fingers => Toward::Fingers,
            Toward::Away => Toward::Abs(Dir::IN),
        }
    }
    fn parts(self) -> (u8, Dir) {
        match self {
            Toward::Abs(d) => (0, d),
            Toward::Own(d) => (1, d),
            Toward::Mid(d) => (2, d),
            Toward::Fingers => (3, Dir::ZERO),
            Toward::Away => (0, Dir::OUT),
        }
    }
    /// Two words of one direction phrase together (前 + 斜下方, 两侧 + 上方, 右 + 斜前方);
    /// `None` where they contradict each other (前后, 上下: two directions, not one).
    fn and(self, o: Toward) -> Option<Toward> {
        let ((ka, a), (kb, b)) = (self.parts(), o.parts());
        if a.dot(b) < 0 || ka == 3 || kb == 3 || (a.0 != 0 && b.0 != 0) {
            return None;
        }
        // 斜前方 is forward and toward the midline when alone; beside a side word it is forward.
        let slant_front = |k: u8, d: Dir| k == 2 && d == Dir::OUT;
        let (ka, a) = if slant_front(ka, a) && (kb != 0 || b.0 != 0) {
            (0, Dir::OUT)
        } else {
            (ka, a)
        };
        let (kb, b) = if slant_front(kb, b) && (ka != 0 || a.0 != 0) {
            (0, Dir::OUT)
        } else {
            (kb, b)
        };
        let sum = a.and(b);
        Some(match (ka, kb) {
            (0, 0) => Toward::Abs(sum),
            (1, 0) | (0, 1) | (1, 1) => Toward::Own(sum),
            (2, 0) | (0, 2) | (2, 2) => Toward::Mid(sum),
            _ => return None,
        })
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
    /// 小指外侧 / 小指侧: the little finger's edge, opposite the web.
    Edge,
}

/// How the two hands stand to each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pair {
    /// 掌心相对 / 掌心左右相对 / 拳心相对.
    PalmsFacing,
    /// 掌心上下相对: the right palm down over the left palm up.
    PalmsUpDown,
    /// 掌心前后相对 / 前后相贴: the right palm in, behind… the left palm out, in front of it.
    PalmsFrontBack,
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
    /// 一上一下 / 上下相叠: right above.
    RightAbove,
    /// 一前一后: right in front.
    RightInFront,
    /// 一左一右 / 并排: side by side, apart.
    SideBySide,
    /// 交叉 / 交叉相搭 / 相搭: crossed, touching.
    Crossed,
    /// 相碰 / 互碰 / 相挨 / 相贴 / 相抵 / 靠拢: the hands meet.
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
    /// Away from where the hand is (从左手虎口内抽出, 移开): off the place, out of the base.
    Away(Extent),
    /// A short stroke along the place (划一下, 摸两下, 擦几下), its way not said: along the
    /// surface.
    Stroke,
}

/// Which side of the body a place named with a side word is on (左脸颊, 右肩, 对侧肩).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
    /// 对侧 / 另一侧: the side opposite the hand.
    Opposite,
}

/// How fast a movement is made (快速, 猛, 缓慢).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speed {
    Fast,
    Slow,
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
    /// The place just read was named with a side word.
    Side(Side),
    /// The part of the hand the clause speaks of (食指尖抵于…, 手腕贴于…, 拇、食指捏…), as the
    /// description's contact word (`palm`, `wrist`, `thumb`…, or `tips` for the fingertips of
    /// whatever shape), and the shape those fingers take to hold something.
    Part {
        contact: &'static str,
        grip: Option<&'static str>,
        /// The handshape of those fingers held out (食指: the index), for a hand the book gives
        /// no other shape.
        shape: Option<&'static str>,
    },
    Move(Motion),
    Repeat(u32),
    /// 重复一次: the movement is made that many times more.
    RepeatMore(u32),
    /// The hand's shape changes into this over the movement (撮合, 张开, 握拳).
    ToShape(&'static str),
    /// The fingers take this shape to hold a place (捏住耳垂, 握住左手腕): the hand's shape if it
    /// has none yet, else the shape it changes into.
    Grip(&'static str),
    /// The fingers bend and straighten (`bend`: 弯动), are bent (`bent`: 食指弯曲, the hand's
    /// shape, or the shape it changes into), pinch and open (捏动, 开合) or flick open (弹动).
    Flex(&'static str),
    /// The fingers bend toward a direction (向内弯动); a hand with nothing to bend (a fist)
    /// bends at the wrist.
    Bend(Toward),
    /// The fingers flutter or rub (互捻, 抖动 of the fingers).
    Wiggle,
    /// The wrist turns (翻转, 转腕); a facing that follows is where it ends.
    Turn,
    /// The wrist turns the fingers toward a direction (向下转腕, 食指向下转动).
    TurnToward(Toward),
    /// How big the movement is (幅度要大些).
    Size(Extent),
    Speed(Speed),
    Together,
    Alternating,
    /// 互换位置: the two hands move past each other into each other's place.
    Swap,
    /// 分开 / 打开: the two hands part, or one hand's fingers open.
    Apart,
    /// The hand holds still (左手不动).
    Still,
    Face(&'static str),
    Head(&'static str),
    Mouth(&'static str),
    /// An explanation or a note (表示…, 如…状): read, nothing to sign.
    Note,
    /// Something the book says that the description format cannot say (闭眼, 身体前倾, 书空):
    /// read, and shown as not expressed.
    Unexpressed(&'static str),
    /// The two hands form a character or a shape (搭成“人”字形): the hands meet.
    Compose(&'static str),
    /// 其他三指直立 after a ring of thumb and index: the OK hand.
    OthersOut,
    /// 然后, 再: what the clause says next comes later (a form or a facing then is where the
    /// hand ends).
    Then,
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

/// Handshape phrases and the table's shape for each (the longest phrase at the cursor wins).
/// A phrase ending in a form word (直立, 横伸…) leaves the form to [`FORMS`].
const SHAPES: &[(&str, &str)] = &[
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
    ("五指稍张开", "finger2345"),
    ("五指微张", "finger2345"),
    ("五指分开", "finger2345"),
    ("五指撮合", "bunch"),
    ("五指相捏", "bunch"),
    ("五指捏合", "bunch"),
    ("五指微曲", "curved"),
    ("五指自然弯曲", "curved"),
    ("五指弯曲", "claw"),
    ("五指并拢", "flat"),
    ("五指伸直", "flat"),
    ("五指收拢", "bunch"),
    ("手背拱起", "curved"),
    ("手背微拱", "curved"),
    ("拇、食、中指相捏", "pinch3"),
    ("拇、食、中指捏合", "pinch3"),
    ("拇、食、中指伸出", "thumb-index-middle"),
    ("拇、食、中指直立", "thumb-index-middle"),
    ("拇、食、中指分开", "thumb-index-middle"),
    ("拇、食、中指直立分开", "thumb-index-middle"),
    ("拇、食、小指直立", "thumb-index-pinky"),
    ("拇、食、小指伸出", "thumb-index-pinky"),
    ("拇、食、小指叉开", "thumb-index-pinky"),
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
    ("拇、食指成形", "c-index"),
    ("拇、食指成“C”形", "c-index"),
    ("拇、食指张开", "c-index"),
    ("拇、食指微张", "c-index"),
    ("拇、食指弯曲", "c-index"),
    ("拇、食指相捏", "pinch"),
    ("拇、食指捏合", "pinch"),
    ("拇、中指相捏", "pinch"),
    ("拇、小指相捏", "pinch"),
    ("拇、中、无名指相捏", "pinch3"),
    ("拇、中、无名、小指捏成圆形", "o"),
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
    ("食、中、无名指叉开", "finger234"),
    ("食、中、无名、小指叉开", "finger2345-thumbin"),
    ("拇、食、中指叉开", "thumb-index-middle"),
    ("虚握屈肘", "hollow"),
    ("中、无名、小指直立分开", "finger345"),
    ("中、无名、小指横伸分开", "finger345"),
    ("中、无名、小指分开", "finger345"),
    ("中、无名、小指横伸", "finger345"),
    ("中、无名、小指直立", "finger345"),
    ("食、中指直立分开", "finger23spread"),
    ("食、中指横伸分开", "finger23spread"),
    ("食、中指微曲分开", "bent23"),
    ("食、中指分开", "finger23spread"),
    ("食、中指稍分开", "finger23spread"),
    ("食、中指叉开", "finger23spread"),
    ("食、中指前后叉开", "finger23spread"),
    ("食、中指直立并拢", "finger23"),
    ("食、中指横伸并拢", "finger23"),
    ("食、中指并拢", "finger23"),
    ("食、中指直立相叠", "cross23"),
    ("食、中指横伸相叠", "cross23"),
    ("食、中指相叠", "cross23"),
    ("食、中指弯曲", "bent23"),
    ("食、中指微曲", "bent23"),
    ("食、中指并拢弯曲", "bent23"),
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
const FINGER_SUBJECTS: &[(&str, &str)] = &[
    ("食、中、无名、小指", "finger2345-thumbin"),
    ("食、中、无名指", "finger234"),
    ("中、无名、小指", "finger345"),
    ("拇、食、中指", "thumb-index-middle"),
    ("拇、食、小指", "thumb-index-pinky"),
    ("食、中指", "finger23"),
    ("食、小指", "horns"),
    ("拇、食指", "L"),
    ("拇、小指", "thumb-pinky"),
    ("食指", "finger2"),
    ("中指", "finger2"),
    ("拇指", "thumb-out"),
    ("小指", "finger5"),
];

const FORMS: &[(&str, Form)] = &[
    ("平伸", Form::Level),
    ("平放", Form::Level),
    ("横伸", Form::Across),
    ("横放", Form::Across),
    ("直立", Form::Upright),
    ("竖立", Form::Upright),
    ("竖起", Form::Upright),
    ("侧立", Form::Sideways),
    ("侧伸", Form::Sideways),
    ("横立", Form::AcrossUpright),
    ("斜伸", Form::Slanting),
    ("斜立", Form::SlantingUp),
    ("垂立", Form::Hanging),
    ("下垂", Form::Hanging),
    ("自然下垂", Form::Hanging),
];

/// The words a direction phrase is made of ([`direction`] joins up to three: 前 + 斜下方,
/// 两侧 + 上方); the longest at the cursor wins.
const DIRECTION_WORDS: &[(&str, Toward)] = &[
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
    ("左后方", Toward::Abs(Dir(1, 0, -1))),
    ("右后方", Toward::Abs(Dir(-1, 0, -1))),
    ("斜上方", Toward::Abs(Dir(0, 1, 1))),
    ("斜下方", Toward::Abs(Dir(0, -1, 1))),
    ("斜前方", Toward::Mid(Dir::OUT)),
    ("斜后方", Toward::Abs(Dir::IN)),
    ("上方", Toward::Abs(Dir::UP)),
    ("下方", Toward::Abs(Dir::DOWN)),
    ("前方", Toward::Abs(Dir::OUT)),
    ("后方", Toward::Abs(Dir::IN)),
    ("身后", Toward::Abs(Dir::IN)),
    ("肩后", Toward::Abs(Dir::IN)),
    ("脑后", Toward::Abs(Dir::IN)),
    ("左侧", Toward::Abs(Dir::LEFT)),
    ("右侧", Toward::Abs(Dir::RIGHT)),
    ("左右两侧", Toward::OWN_SIDE),
    ("左右斜前方", Toward::Own(Dir::OUT)),
    ("两侧", Toward::OWN_SIDE),
    ("外侧", Toward::OWN_SIDE),
    // 双手向一侧移动: both hands to one side, the dominant hand's.
    ("一侧", Toward::Abs(Dir::RIGHT)),
    ("同侧", Toward::OWN_SIDE),
    ("侧方", Toward::OWN_SIDE),
    ("两边", Toward::OWN_SIDE),
    ("一边", Toward::Abs(Dir::RIGHT)),
    ("另一侧", Toward::MIDLINE),
    ("对侧", Toward::MIDLINE),
    ("中间", Toward::MIDLINE),
    ("中央", Toward::MIDLINE),
    ("内侧", Toward::MIDLINE),
    ("对方", Toward::Abs(Dir::OUT)),
    ("指尖方向", Toward::Fingers),
    ("前", Toward::Abs(Dir::OUT)),
    ("后", Toward::Abs(Dir::IN)),
    ("上", Toward::Abs(Dir::UP)),
    ("下", Toward::Abs(Dir::DOWN)),
    ("内", Toward::Abs(Dir::IN)),
    ("里", Toward::Abs(Dir::IN)),
    ("外", Toward::Away),
    ("左", Toward::Abs(Dir::LEFT)),
    ("右", Toward::Abs(Dir::RIGHT)),
    ("高", Toward::Abs(Dir::UP)),
    ("低", Toward::Abs(Dir::DOWN)),
];

/// Places on the body (the longest at the cursor wins); a side word before them (左/右/对侧) is
/// read as [`Fact::Side`].
const BODY_PLACES: &[(&str, &str)] = &[
    ("头顶上方", "head-top"),
    ("头顶", "head-top"),
    ("头上方", "head-top"),
    ("头上", "head-top"),
    ("头一侧上方", "head-top"),
    ("头两侧上方", "head-top"),
    ("头前上方", "neutral-high"),
    ("头部一侧", "ear"),
    ("头一侧", "ear"),
    ("头两侧", "ear"),
    ("头左侧", "ear"),
    ("头右侧", "ear"),
    ("头侧", "ear"),
    ("头前", "neutral-high"),
    ("头发", "head-top"),
    ("头部", "forehead"),
    ("前额", "forehead"),
    ("额头", "forehead"),
    ("额部", "forehead"),
    ("额前", "forehead"),
    ("额", "forehead"),
    ("太阳穴", "forehead"),
    ("眉心", "forehead"),
    ("眉间", "forehead"),
    ("眉毛", "eyes"),
    ("眉", "eyes"),
    ("眼睛", "eyes"),
    ("眼部", "eyes"),
    ("眼角", "eyes"),
    ("眼前", "eyes"),
    ("双眼", "eyes"),
    ("两眼", "eyes"),
    ("眼", "eyes"),
    ("鼻尖", "nose"),
    ("鼻翼", "nose"),
    ("鼻孔", "nose"),
    ("鼻子", "nose"),
    ("鼻部", "nose"),
    ("鼻梁", "nose"),
    ("鼻下", "nose"),
    ("鼻", "nose"),
    ("人中", "mouth"),
    ("嘴角", "mouth"),
    ("嘴部", "mouth"),
    ("嘴边", "mouth"),
    ("嘴唇", "mouth"),
    ("嘴唇部", "mouth"),
    ("上嘴唇", "mouth"),
    ("下嘴唇", "mouth"),
    ("上唇", "mouth"),
    ("下唇", "mouth"),
    ("唇部", "mouth"),
    ("嘴", "mouth"),
    ("口部", "mouth"),
    ("唇", "mouth"),
    ("牙齿", "mouth"),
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
    ("两耳", "ear"),
    ("双耳", "ear"),
    ("耳", "ear"),
    ("颈部", "neck"),
    ("脖子", "neck"),
    ("脖颈儿", "neck"),
    ("脖颈", "neck"),
    ("咽喉部", "neck"),
    ("咽喉", "neck"),
    ("喉部", "neck"),
    ("喉咙", "neck"),
    ("领口", "neck"),
    ("颈", "neck"),
    ("肩部", "shoulder"),
    ("肩膀", "shoulder"),
    ("肩头", "shoulder"),
    ("肩", "shoulder"),
    ("胸部", "chest"),
    ("胸口", "chest"),
    ("心口", "chest"),
    ("心脏部位", "chest"),
    ("心脏", "chest"),
    ("胸前", "neutral"),
    ("腹部", "belly"),
    ("下腹部", "belly"),
    ("腹前", "neutral-low"),
    ("肚子", "belly"),
    ("腰部", "side"),
    ("腰间", "side"),
    ("腰", "side"),
    ("胸", "chest"),
    ("腹", "belly"),
    ("身前", "neutral"),
    // 齐胸部: at the height of the chest, in front.
    ("齐胸部", "neutral"),
    ("齐胸", "neutral"),
    ("齐肩", "neutral-high"),
    ("齐头", "neutral-high"),
    ("齐腰", "neutral-low"),
    ("身上", "chest"),
    ("胸前衣服", "chest"),
    ("衣角", "belly"),
    ("衣领", "neck"),
    ("领子", "neck"),
    ("身体一侧", "side"),
    ("身体两侧", "side"),
    ("身旁", "side"),
    ("身侧", "side"),
    ("身体前", "neutral"),
    ("面前", "neutral-high"),
    ("脸前", "neutral-high"),
];

/// Places of the body the description has no word for, the nearest it has, and what is lost.
const BODY_PLACES_NEAR: &[(&str, &str, &str)] = &[
    (
        "后脑勺",
        "head-top",
        "the back of the head, which the description has no place for",
    ),
    (
        "后脑",
        "head-top",
        "the back of the head, which the description has no place for",
    ),
    (
        "脑后",
        "head-top",
        "the back of the head, which the description has no place for",
    ),
    (
        "腋下",
        "side",
        "the armpit, which the description has no place for",
    ),
    (
        "腿部",
        "neutral-low",
        "the legs, which the description has no place for",
    ),
    (
        "大腿",
        "neutral-low",
        "the legs, which the description has no place for",
    ),
    (
        "膝盖",
        "neutral-low",
        "the legs, which the description has no place for",
    ),
    (
        "膝部",
        "neutral-low",
        "the legs, which the description has no place for",
    ),
    (
        "背部",
        "side",
        "the back, which the description has no place for",
    ),
    (
        "后背",
        "side",
        "the back, which the description has no place for",
    ),
    (
        "臀部",
        "side",
        "the hips, which the description has no place for",
    ),
    ("胃部", "belly", ""),
    ("肚脐", "belly", ""),
    ("小腹", "belly", ""),
    ("乳房", "chest", ""),
    ("锁骨", "chest", ""),
];

/// Points of the other (left) hand, after 左手 / 左拳 (the longest at the cursor wins).
const OTHER_HAND: &[(&str, &str)] = &[
    ("掌心", "other-palm"),
    ("手心", "other-palm"),
    ("掌面", "other-palm"),
    ("手掌", "other-palm"),
    ("掌根", "other-palm"),
    ("小鱼际", "other-palm"),
    ("掌", "other-palm"),
    ("拳心", "other-palm"),
    ("手背", "other-back"),
    ("拳背", "other-back"),
    ("背", "other-back"),
    ("指尖", "other-tips"),
    ("中指尖", "other-tips"),
    ("四指", "other-fingers"),
    ("手指", "other-fingers"),
    ("食、中指", "other-fingers"),
    ("中、无名指", "other-fingers"),
    ("无名、小指", "other-fingers"),
    ("食、中、无名、小指", "other-fingers"),
    ("食、中、无名指", "other-fingers"),
    ("各指", "other-fingers"),
    ("五指", "other-fingers"),
    ("三指", "other-fingers"),
    ("两指", "other-fingers"),
    ("中指", "other-fingers"),
    ("无名指", "other-fingers"),
    ("指背", "other-fingers"),
    ("拇指背", "other-thumb"),
    ("拇指尖", "other-thumb"),
    ("拇指", "other-thumb"),
    ("虎口", "other-thumb"),
    ("拳眼", "other-thumb"),
    ("食指尖", "other-index"),
    ("食指根部", "other-index"),
    ("食指背", "other-index"),
    ("食指", "other-index"),
    ("小指尖", "other-tips"),
    ("小指", "other-tips"),
    ("手腕", "other-wrist"),
    ("腕部", "other-wrist"),
    ("腕", "other-wrist"),
    ("脉门", "other-wrist"),
    ("小臂", "other-wrist"),
    ("前臂", "other-wrist"),
    ("手臂", "other-wrist"),
];

/// The other hand's edges and sides, after 左手 (左手小指外侧): the nearest point named.
const OTHER_HAND_EDGES: &[(&str, &str)] = &[
    ("小指外侧", "other-palm"),
    ("小指下缘", "other-palm"),
    ("小指侧", "other-palm"),
    ("下缘", "other-palm"),
];

/// The other arm, after 左 (左小臂, 左上臂): the wrist is the nearest point of the other hand;
/// above it (上臂, 肘) the description has no place, and the draft says so.
const OTHER_ARM: &[(&str, &str, Option<&str>)] = &[
    ("左小臂", "other-wrist", None),
    ("左前臂", "other-wrist", None),
    ("左手臂", "other-wrist", None),
    ("左臂", "other-wrist", None),
    ("左腕", "other-wrist", None),
    ("左上臂", "other-wrist", Some(ABOVE_WRIST)),
    ("左肘窝", "other-wrist", Some(ABOVE_WRIST)),
    ("左肘部", "other-wrist", Some(ABOVE_WRIST)),
    ("左肘", "other-wrist", Some(ABOVE_WRIST)),
    ("对侧上臂", "other-wrist", Some(ABOVE_WRIST)),
];

const ABOVE_WRIST: &str = "a place on the other arm above its wrist (上臂, 肘)";
pub const LEFT_ON_RIGHT: &str = "the left hand acting on the right hand (a base is the left hand)";

/// Words after a place that say where beside or on it the hand is: read with the place
/// (前额一侧, 左手虎口内, 胸部正中); the place is the nearest the description names.
const PLACE_SUFFIXES: &[&str] = &[
    "两侧",
    "一侧",
    "右侧",
    "左侧",
    "外侧",
    "内侧",
    "正前方",
    "前方",
    "上方",
    "下方",
    "正中",
    "中间",
    "中部",
    "中央",
    "部位",
    "周围",
    "附近",
    "旁边",
    "根部",
    "关节",
    "指缝间",
    "指缝",
    "之间",
    "上端",
    "下端",
    "上部",
    "下部",
    "前",
    "后",
    "旁",
    "处",
    "上",
    "下",
    "边",
    "外",
    "内",
    "中",
    "间",
    "里",
    "皮肤",
    "衣服",
    "衣袖",
    "衣襟",
    "衣角",
    "衣领",
];

/// Verbs before a place that put the hand on it (touching).
const TOUCH_VERBS: &[&str] = &[
    "贴于",
    "贴在",
    "抵于",
    "抵在",
    "抵住",
    "按于",
    "按在",
    "按住",
    "靠于",
    "靠在",
    "触于",
    "触到",
    "捂于",
    "捂在",
    "放于",
    "搭于",
    "搭在",
    "顶在",
    "顶于",
    "顶住",
    "压住",
    "压在",
    "压于",
    "卡在",
    "卡于",
    "挂在",
    "夹在",
    "垫在",
    "立于",
    "立在",
    "落在",
    "横贴在",
    "横贴于",
    "斜贴于",
    "扣于",
    "罩于",
    "盖于",
    "套于",
    "垫于",
    "夹于",
    "挂于",
    "搁在",
    "搁于",
    "架在",
    "架于",
    "按压",
    "贴",
    "抵",
    "按",
    "捂",
    "触",
    "托住",
    "托在",
    "罩住",
    "扣在",
    "扣住",
    "盖住",
    "盖在",
];
/// Verbs before a place that put the hand at it (near).
const AT_VERBS: &[&str] = &[
    "置于",
    "放在",
    "位于",
    "停于",
    "停在",
    "悬于",
    "在",
    "于",
    "靠近",
    "对着",
    "对准",
    "斜向置于",
    "沿着",
    "沿",
];
/// Verbs that take the hand to a place (按向前额, 插入左手虎口内, 移至胸部): a movement that ends
/// there, touching.
const PATH_VERBS: &[&str] = &[
    "移至",
    "移到",
    "移动到",
    "移动至",
    "划至",
    "划到",
    "移向",
    "划向",
    "伸向",
    "贴向",
    "按向",
    "碰向",
    "砸向",
    "压向",
    "靠向",
    "顶向",
    "抓向",
    "盖向",
    "罩向",
    "套向",
    "插向",
    "插入",
    "扣向",
    "移入",
    "伸入",
    "放入",
    "放到",
    "落至",
    "落到",
    "拍向",
    "打向",
    "指至",
    "搭向",
    "捂向",
    "拉至",
    "拉向",
    "推向",
    "推至",
    "甩向",
    "挥向",
    "戳向",
    "点向",
    "刺向",
    "钻入",
    "套在",
    "套入",
    "扎向",
    "敲向",
    "撞向",
    "摸向",
    "抹向",
    "贴到",
];

/// Face expressions 面露…的表情 names, mapped on the generator's.
const FACES: &[(&str, &str)] = &[
    ("思考", "thinking"),
    ("思索", "thinking"),
    ("沉思", "thinking"),
    ("回忆", "thinking"),
    ("疑问", "brows-up"),
    ("疑惑", "brows-up"),
    ("询问", "brows-up"),
    ("期待", "brows-up"),
    ("惊讶", "wide-eyes"),
    ("吃惊", "wide-eyes"),
    ("惊奇", "wide-eyes"),
    ("惊恐", "wide-eyes"),
    ("恐怖", "wide-eyes"),
    ("害怕", "wide-eyes"),
    ("恐惧", "wide-eyes"),
    ("紧张", "wide-eyes"),
    ("难受", "sad"),
    ("痛苦", "sad"),
    ("悲伤", "sad"),
    ("伤心", "sad"),
    ("难过", "sad"),
    ("为难", "sad"),
    ("失望", "sad"),
    ("遗憾", "sad"),
    ("委屈", "sad"),
    ("愁容", "sad"),
    ("愧色", "sad"),
    ("愧疚", "sad"),
    ("抑郁", "sad"),
    ("自卑", "sad"),
    ("恳求", "sad"),
    ("疲劳", "sad"),
    ("依恋不舍", "sad"),
    ("高兴", "smile"),
    ("喜悦", "smile"),
    ("愉快", "smile"),
    ("开心", "smile"),
    ("满意", "smile"),
    ("赞赏", "smile"),
    ("欣赏", "smile"),
    ("喜爱", "smile"),
    ("怜爱", "smile"),
    ("得意", "smile"),
    ("笑容", "smile"),
    ("微笑", "smile"),
    ("笑意", "smile"),
    ("生气", "frown"),
    ("愤怒", "frown"),
    ("厌恶", "frown"),
    ("憎恶", "frown"),
    ("不满", "frown"),
    ("否定", "frown"),
    ("凶恶", "frown"),
    ("狰狞", "frown"),
    ("仇恨", "frown"),
    ("怨恨", "frown"),
    ("烦躁", "frown"),
    ("鄙夷", "frown"),
    ("蛮横", "frown"),
    ("严肃", "brows-down"),
    ("坚毅", "brows-down"),
    ("焦急", "brows-down"),
    ("怀疑", "squint"),
    ("舒缓", "smile"),
    ("娇媚", "smile"),
    ("惬意", "smile"),
    ("钦佩", "smile"),
    ("和蔼", "smile"),
    ("和蔼谦恭", "smile"),
    ("轻松", "smile"),
    ("爱慕", "smile"),
    ("慈祥", "smile"),
    ("赞许", "smile"),
    ("舒适", "smile"),
    ("自豪", "smile"),
    ("自信", "smile"),
    ("享受", "smile"),
    ("喜欢", "smile"),
    ("溺爱", "smile"),
    ("优雅", "smile"),
    ("责问", "frown"),
    ("凶", "frown"),
    ("恶意", "frown"),
    ("邪恶", "frown"),
    ("解恨", "frown"),
    ("不服气", "frown"),
    ("不耐烦", "frown"),
    ("急躁", "frown"),
    ("轻蔑", "frown"),
    ("不屑一顾", "frown"),
    ("诅咒", "frown"),
    ("威胁", "frown"),
    ("阴险", "frown"),
    ("厌烦", "frown"),
    ("厌倦", "frown"),
    ("苦恼", "sad"),
    ("苦", "sad"),
    ("失落", "sad"),
    ("不舒服", "sad"),
    ("无力", "sad"),
    ("有气无力", "sad"),
    ("舍不得", "sad"),
    ("祈求", "sad"),
    ("怜悯", "sad"),
    ("屈从", "sad"),
    ("不安", "sad"),
    ("猜疑", "squint"),
    ("不信任", "squint"),
    ("疑难", "brows-up"),
    ("困惑", "brows-up"),
    ("不确定", "brows-up"),
    ("警觉", "wide-eyes"),
    ("慌张", "wide-eyes"),
    ("疯狂", "wide-eyes"),
    ("威武", "brows-down"),
    ("激昂", "brows-down"),
    ("有劲", "brows-down"),
    ("用力", "brows-down"),
    ("吃力", "brows-down"),
    ("严厉", "brows-down"),
    ("焦虑", "brows-down"),
];
const OTHER_FACE: &str = "a face the description has no word for";

/// Counts: 一下, 两下, 几下, 两圈…
const COUNTS: &[(&str, u32)] = &[
    ("一下", 1),
    ("两下", 2),
    ("二下", 2),
    ("三下", 3),
    ("四下", 4),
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
const MOVE_VERBS: &[&str] = &[
    "移动", "移向", "移至", "移到", "移出", "移入", "移开", "移", "伸出", "伸去", "伸入", "伸",
    "划动", "划出", "划向", "划至", "划", "拨动", "拨", "挥动", "挥", "甩动", "甩出", "甩", "推出",
    "推动", "推", "拉开", "拉动", "拉出", "拉", "滑动", "滑出", "滑", "抬起", "抬", "按动", "按",
    "指", "顿", "压", "下压", "微移", "微动", "动", "捋", "抹", "擦", "扔", "抽出", "拔出", "钻出",
    "插", "提", "挑", "翘", "举起", "举", "沉", "落下", "落", "切", "击", "搂", "勾", "顶出", "顶",
    "撇", "撇动", "掰动", "掰", "扳动", "扳", "颠动", "扇动", "扇", "铲动", "刨动", "扒动", "平移",
    "倒下", "垂下", "跳动", "弹起", "跳起", "收进", "收回", "升起", "上升", "下降", "降", "拽",
    "拽动", "揪", "扯", "扯动", "拖动", "拖", "晃动", "晃", "摆动", "摆", "伸开", "打开", "分开",
    "弹出", "飞出", "冲出", "转出", "离开", "绕出", "穿过", "越过", "扫动", "扫", "砍", "劈下",
    "劈", "撞", "送出", "送", "夹", "放下", "升", "捅", "戳", "刺", "插入", "溜", "爬", "爬动",
    "走动", "走", "跑", "游动", "蹬", "踢", "飘动", "飘", "流动", "流", "旋出", "横划", "竖划",
    "斜划", "横切", "侧切", "竖切", "横移", "斜移", "平划", "划过", "移过", "掠过",
];
/// Verbs written 一X (向上一提, 向下一顿): a short, sharp stroke.
const SHORT_VERBS: &[&str] = &[
    "顿", "指", "按", "抬", "提", "挑", "翘", "举", "伸", "抹", "划", "拨", "拉", "推", "甩", "挥",
    "扔", "沉", "点", "插", "切", "击", "搂", "勾", "顶", "撇", "拽", "揪", "压", "扳", "掰", "砍",
    "劈", "扫", "送", "放", "捅", "戳", "刺", "撞", "扯", "拖", "弹", "晃", "摆", "转", "扭", "拧",
];
/// Verbs that turn the wrist toward a direction (向下转腕, 向外翻转).
const TURN_VERBS: &[&str] = &[
    "转腕",
    "翻腕",
    "转动手腕",
    "翻转",
    "翻动",
    "翻开",
    "翻",
    "转动",
    "一转",
    "转",
    "拧动",
    "扭动",
    "拧",
    "扭",
    "旋转",
    "倒下",
    "倒",
];
/// Verbs after a direction that bend the fingers (向内弯动): the hand's fingers flex.
const FLEX_VERBS: &[&str] = &["弯动", "弯曲", "屈动", "勾动", "弯回", "蜷曲", "弯"];

/// Tapping verbs (onto the place, or the other hand).
const TAP_VERBS: &[&str] = &[
    "点动", "点", "碰", "敲", "拍", "弹", "戳", "捅", "叩", "磕", "蹭", "摸", "抚摸", "揉", "刮",
    "砸", "捶", "击", "打", "杵", "敲击", "拍打", "贴", "挠", "抓", "捏", "拧", "砍", "扎", "撞",
    "擦", "抹", "捋", "压", "按", "夹", "扣", "顶", "划",
];

/// Verbs by which fingers take hold of a place, and the shape they hold with where the clause
/// names no fingers (拇、食指捏住: a pinch; 握住: a fist).
const GRIP_VERBS: &[(&str, Option<&str>)] = &[
    ("捏住", Some("pinch")),
    ("捏着", Some("pinch")),
    ("捏", Some("pinch")),
    ("揪住", Some("pinch")),
    ("揪", Some("pinch")),
    ("掐住", Some("pinch")),
    ("掐", Some("pinch")),
    ("握住", Some("fist")),
    ("握着", Some("fist")),
    ("抓住", Some("fist")),
    ("攥住", Some("fist")),
    ("攥", Some("fist")),
    ("夹住", None),
    ("拉住", Some("fist")),
    ("拿住", Some("pinch")),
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
    fn at(&self, lit: &str) -> bool {
        self.rest().starts_with(lit)
    }
    fn eat(&mut self, lit: &str) -> bool {
        if self.rest().starts_with(lit) {
            self.pos += lit.len();
            true
        } else {
            false
        }
    }
    fn eat_any(&mut self, lits: &[&str]) -> bool {
        self.eat_word(lits).is_some()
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
    /// Skips what is quoted at the cursor (“”, “∩”), if a quotation starts there.
    fn eat_quoted(&mut self) -> bool {
        if !self.at("“") {
            return false;
        }
        match self.rest().find('”') {
            Some(end) => {
                self.pos += end + '”'.len_utf8();
                true
            }
            None => false,
        }
    }
}

/// Manner words that say how hard or how far: 微, 稍, 轻轻 (small), 用力 (nothing to sign).
const SMALL_WORDS: &[&str] = &["微微", "微", "稍稍", "稍", "轻轻", "轻", "略", "少许"];

/// Speed words.
const SPEED_WORDS: &[(&str, Speed)] = &[
    ("快速", Speed::Fast),
    ("迅速", Speed::Fast),
    ("突然", Speed::Fast),
    ("猛然", Speed::Fast),
    ("猛地", Speed::Fast),
    ("急速", Speed::Fast),
    ("缓慢", Speed::Slow),
    ("慢慢", Speed::Slow),
    ("缓缓", Speed::Slow),
    ("徐徐", Speed::Slow),
];

/// A direction phrase at the cursor: up to three direction words joined (前 + 斜下方), each
/// optionally slanted (斜向下: down and forward); `方` / `面` / `方向` after it are read too.
fn direction(c: &mut Cur) -> Option<Toward> {
    let mut acc: Option<Toward> = None;
    for _ in 0..3 {
        let at = c.pos;
        let word = c.eat_table(DIRECTION_WORDS).or_else(|| {
            // 斜下: slanting down, so forward too.
            if !c.eat("斜") {
                return None;
            }
            match c.eat_table(DIRECTION_WORDS)? {
                Toward::Abs(a) if a.2 == 0 && a.1 != 0 => Some(Toward::Abs(a.and(Dir::OUT))),
                d => Some(d),
            }
        });
        let Some(word) = word else {
            c.pos = at;
            break;
        };
        // 左手, 右肩: a place's side, not a direction.
        let w = &c.s[at..c.pos];
        if (w == "左" || w == "右")
            && c.rest()
                .starts_with(|ch: char| "手拳臂肘腕肩胸脸耳眼腰腮颊额腿膝脚".contains(ch))
        {
            c.pos = at;
            break;
        }
        let joined = match acc {
            None => Some(word),
            Some(a) => a.and(word),
        };
        match joined {
            Some(j) => acc = Some(j),
            None => {
                c.pos = at;
                break;
            }
        }
        c.eat("方向");
        c.eat("方");
        c.eat("面");
        // 前后, 上下: an axis, not a second word of the direction.
        if c.at("后") || c.at("下方向") {
            break;
        }
    }
    acc
}

/// A place as read: where, on which side, and what about it the description cannot say.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Spot {
    place: &'static str,
    side: Option<Side>,
    unexpressed: Option<&'static str>,
    /// Beside the place, not on it (左手旁, 左手前).
    near: bool,
}

impl Spot {
    fn at(place: &'static str) -> Spot {
        Spot {
            place,
            side: None,
            unexpressed: None,
            near: false,
        }
    }
}

/// Eats the words after a place that say where on or beside it (see [`PLACE_SUFFIXES`]), but
/// not the first of an axis (嘴前前后转动: 前 is the place's, 前后 the movement's).
fn place_suffixes(c: &mut Cur) {
    for _ in 0..3 {
        if ["前后", "上下", "左右", "内外", "里外"]
            .iter()
            .any(|a| c.at(a))
        {
            return;
        }
        if c.eat_word(PLACE_SUFFIXES).is_none() {
            return;
        }
    }
}

/// A place on the body or on the other hand at the cursor.
fn place(c: &mut Cur) -> Option<Spot> {
    let save = c.pos;
    if let Some(s) = other_hand_place(c) {
        return Some(s);
    }
    c.pos = save;
    c.eat("自己的");
    c.eat("自己");
    let side = if c.eat("对侧") || c.eat("另一侧") {
        Some(Side::Opposite)
    } else if c.eat("同侧") || c.eat("两侧") || c.eat("一侧") || c.eat("左右") {
        None
    } else if c.eat("左") {
        Some(Side::Left)
    } else if c.eat("右") {
        Some(Side::Right)
    } else {
        None
    };
    if let Some(&(w, p, lost)) = BODY_PLACES_NEAR
        .iter()
        .filter(|(w, ..)| c.at(w))
        .max_by_key(|(w, ..)| w.len())
    {
        c.pos += w.len();
        place_suffixes(c);
        return Some(Spot {
            side,
            unexpressed: (!lost.is_empty()).then_some(lost),
            ..Spot::at(p)
        });
    }
    if let Some(p) = c.eat_table(BODY_PLACES) {
        // 身前左侧, 胸前右侧: the side after the place.
        let side = side.or(if c.at("左侧") {
            Some(Side::Left)
        } else if c.at("右侧") {
            Some(Side::Right)
        } else {
            None
        });
        place_suffixes(c);
        return Some(Spot {
            side,
            ..Spot::at(p)
        });
    }
    c.pos = save;
    None
}

/// A point of the other hand (左手掌心, 左手虎口内, 左拳, 左小臂) or, for the left hand acting,
/// of the right (右手背: the description cannot put the left hand on the right one).
fn other_hand_place(c: &mut Cur) -> Option<Spot> {
    let save = c.pos;
    if let Some((p, note)) = OTHER_ARM
        .iter()
        .filter(|(w, _, _)| c.at(w))
        .max_by_key(|(w, _, _)| w.len())
        .map(|&(w, p, n)| {
            c.pos += w.len();
            (p, n)
        })
    {
        place_suffixes(c);
        return Some(Spot {
            unexpressed: note,
            ..Spot::at(p)
        });
    }
    let right = if c.eat("左手") || c.eat("左拳") || c.eat("另一手") || c.eat("另一只手")
    {
        false
    } else if c.eat("右手") || c.eat("右拳") || c.eat("右小臂") || c.eat("右臂") {
        true
    } else {
        c.pos = save;
        return None;
    };
    c.eat("的");
    let p = c
        .eat_table(OTHER_HAND_EDGES)
        .or_else(|| c.eat_table(OTHER_HAND))
        .or_else(|| {
            // The other hand's shape: 左手圆形, 左手“”形.
            let at = c.pos;
            if c.eat_quoted() || c.eat("圆形") || c.eat("半圆形") || c.eat("拳") {
                c.eat("形");
                Some("other-hand")
            } else {
                c.pos = at;
                None
            }
        });
    let bare = p.is_none();
    let p = p.unwrap_or("other-hand");
    // 左手背外, 左手拇指旁: beside the point, not on it.
    let beside_point = !bare
        && [
            "外侧", "旁边", "旁", "外", "附近", "周围", "前方", "上方", "一侧",
        ]
        .iter()
        .any(|w| c.at(w));
    // 左手腕的脉门处: the point named again, more closely.
    let p = {
        let at = c.pos;
        match (c.eat("的"), c.eat_table(OTHER_HAND)) {
            (true, Some(q)) => q,
            _ => {
                c.pos = at;
                p
            }
        }
    };
    let at = c.pos;
    place_suffixes(c);
    // A bare 左手 with 旁/前/下 after it: beside the hand, not on it.
    let beside = (bare && c.pos > at) || beside_point;
    Some(Spot {
        unexpressed: right.then_some(LEFT_ON_RIGHT),
        near: beside,
        ..Spot::at(if beside { "other-hand" } else { p })
    })
}

/// Pushes a place as a fact (touching or not; where a movement ends when `end`), with its side
/// and what the description cannot say of it.
fn push_spot(facts: &mut Vec<Fact>, s: Spot, touch: bool, end: bool) {
    // The other hand's points are touched; beside the other hand, not.
    let touch = !s.near && (touch || (s.place.starts_with("other-") && s.place != "other-hand"));
    facts.push(if end {
        Fact::EndPlace {
            place: s.place,
            touch,
        }
    } else {
        Fact::Place {
            place: s.place,
            touch,
        }
    });
    if let Some(side) = s.side {
        facts.push(Fact::Side(side));
    }
    if let Some(u) = s.unexpressed {
        facts.push(Fact::Unexpressed(u));
    }
}

/// The count after a verb (一下, 两下, 几下), if any.
fn count(c: &mut Cur) -> Option<u32> {
    c.eat_table(COUNTS)
}

fn push_count(c: &mut Cur, facts: &mut Vec<Fact>) {
    if let Some(n) = count(c) {
        facts.push(Fact::Repeat(n));
    }
}

/// Explanations and notes: what follows is not signed.
const NOTE_STARTS: &[&str] = &[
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
    "专用于",
    "又表示",
    "以民族",
    "以",
    "既表示",
    "又表示",
    "多表示",
    "多用于",
    "泛指",
    "特指",
    "多指",
];
/// Clause starts of [`NOTE_STARTS`] that are signing, not notes (指一下自己, 指尖朝上,
/// 以指背关节敲…, 其他四指弯动…).
const NOT_NOTES: &[&str] = &[
    "指尖",
    "指一下",
    "指向",
    "指着",
    "指背",
    "指面",
    "指端",
    "指腹",
    "以指",
    "以手",
    "以拇指",
    "以食指",
    "以中指",
    "以小指",
    "以掌",
    "以腕",
    "其他四指",
    "其余四指",
    "其他三指",
    "其余三指",
    "其他手指",
    "其余手指",
];

/// Whether a clause as a whole is an explanation.
fn is_note(text: &str) -> bool {
    // …搭成“工”字形: the hands compose it; 做写字的动作,
    // 打数字“九”的手势: the hand does it. Not notes.
    let starts_note = NOTE_STARTS.iter().any(|n| text.starts_with(n))
        && !NOT_NOTES.iter().any(|n| text.starts_with(n));
    if text.contains("搭成")
        || text.contains("打数字")
        || text.contains("打手指字母")
        || (text.contains('做') && !starts_note)
    {
        return false;
    }
    (NOTE_STARTS.iter().any(|n| text.starts_with(n))
        && !NOT_NOTES.iter().any(|n| text.starts_with(n)))
        || text.ends_with('状')
        || text.ends_with("的样子")
        || text.ends_with("的动作")
        || text.ends_with("之意")
        || text.ends_with("的意思")
        || text.ends_with("字形")
        || text.ends_with("的形状")
        || text.ends_with("的手势")
        || text.ends_with("的姿势")
        || text.contains("代表")
}

/// Words that join the phrases of a clause and say nothing the readers need.
const CONNECTORS: &[&str] = &[
    "然后", "再", "先", "并", "随后", "接着", "后", "又", "边", "一边", "且", "着", "地", "的",
    "从而", "均", "都", "各", "用力", "连续", "反复", "依次", "分别", "也", "而", "或", "和", "与",
    "即可", "成", "至", "处", "由", "同时", "还", "就", "顺势", "随之", "一起", "逐渐", "渐渐",
    "用", "将", "把", "使", "以", "则", "共",
];

/// Reads one clause (no `，` in it) as facts; returns the facts and what was left unread (empty
/// when the clause was read whole).
pub fn read_clause(text: &str) -> (Vec<Fact>, String) {
    let text = text.trim();
    let mut facts = Vec::new();
    if text.is_empty() {
        return (facts, String::new());
    }
    // A note clause is read as a whole; one that starts with a hand (右手如执笔状) still names
    // the hand the clauses after it speak of.
    {
        let mut c = Cur { s: text, pos: 0 };
        if subject(&mut c, &mut facts) && !c.done() && is_note(c.rest()) {
            facts.retain(|f| matches!(f, Fact::Subject(_)));
            facts.push(Fact::Note);
            return (facts, String::new());
        }
        facts.clear();
    }
    if is_note(text) {
        facts.push(Fact::Note);
        return (facts, String::new());
    }
    let mut c = Cur { s: text, pos: 0 };
    while !c.done() {
        let before = c.pos;
        read_step(&mut c, &mut facts);
        if c.pos == before {
            // Skip connecting words the readers do not need; stop at the first unknown.
            match c.eat_word(CONNECTORS) {
                None => return (facts, c.rest().to_string()),
                // 然后, 再: what follows is later (a shape or a facing then is where it ends).
                Some("然后" | "再" | "接着" | "随后") => facts.push(Fact::Then),
                Some(_) => {}
            }
        }
    }
    if at_once(text, &facts) {
        facts.push(Fact::Unexpressed(AT_ONCE));
    }
    (facts, String::new())
}

const AT_ONCE: &str = "two movements made at once (边…边…)";

/// 边 A 边 B (边晃动边移动): two paths at the same time, which a description makes one after the
/// other (a path and a change of shape or a wiggle at once it can make).
fn at_once(text: &str, facts: &[Fact]) -> bool {
    let paths = facts
        .iter()
        .filter(|f| matches!(f, Fact::Move(m) if !matches!(m, Motion::Tap)))
        .count();
    text.matches('边').count() >= 2 && paths >= 2
}

/// One reader: consumes a phrase at the cursor and pushes what it says, or returns false
/// (the cursor and the facts are put back).
type Reader = fn(&mut Cur, &mut Vec<Fact>) -> bool;

/// The readers, in the order they are tried at each point of a clause: the hand first, then
/// what it is (shape, form, facing), then what it does.
const READERS: &[Reader] = &[
    subject,
    letter_shape,
    number_shape,
    bent_hand,
    shape,
    finger_form,
    shape_detail,
    facet,
    hand_part,
    form,
    pair,
    composition,
    still,
    face,
    head,
    mouth,
    eyes,
    body,
    written,
    named_action,
    becomes,
    path_figure,
    on_hip,
    size,
    spacing,
    speed,
    repeat_more,
    swap,
    apart,
    shape_change,
    grip,
    flex,
    flick,
    wiggle,
    turn,
    together,
    alternating,
    to_and_fro,
    circle,
    path_shape,
    from_to,
    toward,
    path_to,
    place_with_verb,
    tap,
    point,
    bare_place,
    bare_verb,
    bare_count,
];

/// One phrase at the cursor, if any reader knows it.
fn read_step(c: &mut Cur, facts: &mut Vec<Fact>) {
    for r in READERS {
        let (at, n) = (c.pos, facts.len());
        if r(c, facts) && c.pos > at {
            return;
        }
        c.pos = at;
        facts.truncate(n);
    }
}

/// The hand a clause speaks of: 一手, 右手, 双手, 左拳 (a fist).
fn subject(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let at = c.pos;
    let Some(w) = c.eat_table(&[
        ("一手（或双手）", Who::One),
        ("一手", Who::One),
        ("右手", Who::Right),
        ("左手", Who::Left),
        ("双手", Who::Both),
        ("两手", Who::Both),
        ("右拳", Who::Right),
        ("左拳", Who::Left),
        ("双拳", Who::Both),
        ("两拳", Who::Both),
        ("右臂", Who::Right),
        ("左臂", Who::Left),
        ("左小臂", Who::Left),
        ("右小臂", Who::Right),
        ("双臂", Who::Both),
        ("两臂", Who::Both),
        // 一上一下 puts the right hand above: the lower hand is the left.
        ("下边的手", Who::Left),
        ("下面的手", Who::Left),
        ("上边的手", Who::Right),
        ("上面的手", Who::Right),
    ]) else {
        return false;
    };
    // 左手掌心 as a place is the other hand's point, not the subject: only at a clause's start
    // or after a connector does 左手 name the hand.
    if w == Who::Left && facts.iter().any(|f| !matches!(f, Fact::Speed(_))) {
        return false;
    }
    facts.push(Fact::Subject(w));
    if c.s[at..c.pos].ends_with('拳') {
        facts.push(Fact::Shape("fist"));
    }
    true
}

/// 打手指字母“X”的指式: the letter's handshape.
fn letter_shape(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("连续");
    c.eat("依次");
    if !c.eat("打手指字母“") {
        return false;
    }
    let rest = c.rest();
    let Some(end) = rest.find('”') else {
        return false;
    };
    let letter = &rest[..end];
    let Some(&(_, shape)) = LETTER_SHAPES.iter().find(|(l, _)| *l == letter) else {
        return false;
    };
    c.pos += end + '”'.len_utf8();
    facts.push(Fact::Shape(shape));
    // 打手指字母“C”“M”的指式: one letter, then the next (the shape it changes into).
    let mut more = 0;
    while c.at("“") {
        let rest = c.rest();
        let Some(end) = rest.find('”') else { break };
        let letter = &rest["“".len()..end];
        let Some(&(_, next)) = LETTER_SHAPES.iter().find(|(l, _)| *l == letter) else {
            break;
        };
        c.pos += end + '”'.len_utf8();
        more += 1;
        if more == 1 {
            facts.push(Fact::ToShape(next));
        }
    }
    if more > 1 {
        facts.push(Fact::Unexpressed("several handshapes one after another"));
    }
    c.eat("的指式");
    c.eat("指式");
    true
}

/// 五指与手掌成“┐”形, 四指与手掌成直角: the fingers bent square at the knuckles.
fn bent_hand(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !(c.eat("五指与手掌成") || c.eat("四指与手掌成") || c.eat("食、中、无名、小指与手掌成"))
    {
        return false;
    }
    if !(c.eat("直角") || (c.eat_quoted() && c.eat("形"))) {
        return false;
    }
    facts.push(Fact::Shape("flat-bent"));
    true
}

/// Fingers that form a shape the book draws (拇、食指成“亻”形, 五指成“”形): the table's nearest.
const DRAWN_SHAPES: &[(&str, &str)] = &[
    ("拇、食指", "c-index"),
    ("拇、中指", "c-index"),
    ("五指", "cee"),
    ("五指微张", "cee"),
    ("拇、食、中指", "claw"),
    ("食、中指", "bent23"),
    ("四指", "flat-bent"),
];

fn shape(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let at = c.pos;
    if let Some(s) = c.eat_table(DRAWN_SHAPES) {
        if c.eat("成") && (c.eat_quoted() || c.eat("大圆形") || c.eat("椭圆形") || c.eat("方形"))
        {
            c.eat("形");
            facts.push(Fact::Shape(s));
            return true;
        }
        c.pos = at;
    }
    match c.eat_table(SHAPES) {
        Some(s) => {
            facts.push(Fact::Shape(s));
            true
        }
        None => false,
    }
}

/// The fingers of a handshape: a finger of the hand against another of the same hand
/// (拇指尖按于食指根部, 拇指搭在食指上), or a finger held apart (拇指张开, 拇指不动): details of
/// the shape the handshape already names, read as notes.
fn shape_detail(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    const FINGERS: &[&str] = &[
        "拇指尖",
        "拇指",
        "食指尖",
        "食指",
        "中指尖",
        "中指",
        "无名指",
        "小指尖",
        "小指",
        "其他四指",
        "其余四指",
        "其他三指",
        "其余三指",
        "其他手指",
        "其余手指",
        "四指",
        "三指",
        "指尖",
        "掌心",
    ];
    const DETAILS: &[&str] = &[
        "不动",
        "在下",
        "在上",
        "在前",
        "在后",
        "张开",
        "伸出",
        "伸直",
        "弯回",
        "内扣",
        "弯曲",
        "微曲",
        "蜷曲",
        "握拳",
        "握住",
        "收拢",
        "并拢",
        "分开",
        "贴于掌心",
        "贴在掌心",
        "按于掌心",
        "横搭",
        "搭在中指上",
        "压住中指",
        "压住其他三指",
        "自然弯曲",
        "稍分开",
        "抵于掌心",
        "凹进",
        "弯回",
    ];
    // Of the fingers besides those named (其他三指直立): how they are held, forms too.
    const OTHERS_HELD: &[&str] = &[
        "直立分开",
        "直立",
        "伸直分开",
        "伸直",
        "自然伸出",
        "伸出",
        "分开",
    ];
    const AGAINST: &[&str] = &[
        "按于", "按在", "贴于", "贴在", "搭在", "搭于", "抵于", "抵住", "压住", "压在", "靠在",
        "靠于", "贴", "按", "抵", "在",
    ];
    let Some(fingers) = c.eat_word(FINGERS) else {
        return false;
    };
    let detail_at = c.pos;
    let others = fingers.starts_with("其");
    let detail = c.eat_word(DETAILS).or_else(|| {
        if others {
            c.eat_word(OTHERS_HELD)
        } else {
            None
        }
    });
    if let Some(detail) = detail {
        // A ring, 其他三指直立: the OK hand.
        if fingers.ends_with("三指")
            && (detail.contains("直立") || detail.contains("伸"))
            && c.done()
        {
            facts.push(Fact::OthersOut);
            return true;
        }
        // 指尖稍分开 (of a shape) is the shape's detail; 指尖 with a movement, not.
        if fingers == "指尖" && !detail.contains("掌心") {
            c.pos = detail_at;
            return false;
        }
        // 拇指张开 before a movement of the hand (拇指张开，然后…) is still a detail; a
        // detail word followed by more (拇指张开并…) is left to the other readers.
        if !c.done() {
            return false;
        }
        facts.push(Fact::Note);
        return true;
    }
    if c.eat_word(AGAINST).is_none() {
        return false;
    }
    if c.eat_word(FINGERS).is_none() {
        return false;
    }
    c.eat_any(&[
        "根部",
        "中部",
        "指尖",
        "上",
        "下",
        "侧",
        "背",
        "第一指节",
        "指节",
    ]);
    if !c.done() {
        return false;
    }
    facts.push(Fact::Note);
    true
}

/// A finger and its form: 食指直立, 食指横伸.
fn finger_form(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let Some(shape) = c.eat_table(FINGER_SUBJECTS) else {
        return false;
    };
    c.eat("并排");
    c.eat_any(&["先", "均", "都", "再"]);
    let Some(form) = c.eat_table(FORMS) else {
        return false;
    };
    // 食、中指直立分开, 食指直立微曲: the form, then the fingers spread or a little bent.
    let shape = if c.eat("分开") {
        match shape {
            "finger23" => "finger23spread",
            s => s,
        }
    } else if c.eat("微曲") {
        match shape {
            "finger2" => "hook2",
            "finger23" => "bent23",
            s => s,
        }
    } else {
        shape
    };
    facts.push(Fact::Shape(shape));
    facts.push(Fact::Form(form));
    true
}

/// Facings (掌心向下, 指尖朝前上方, 虎口朝内, 手背向外) and pairs of facets (掌心相对), or the
/// facet as the part of the hand the clause speaks of (指尖抵于…).
fn facet(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let start = c.pos;
    let Some((facet, contact)) = c.eat_table(&[
        ("掌心", (Facet::Palm, "palm")),
        ("手心", (Facet::Palm, "palm")),
        ("掌面", (Facet::Palm, "palm")),
        ("拳心", (Facet::Palm, "palm")),
        ("指面", (Facet::Palm, "tips")),
        ("手背", (Facet::Back, "palm")),
        ("掌背", (Facet::Back, "palm")),
        ("拳背", (Facet::Back, "palm")),
        ("中节指指背", (Facet::Back, "middle")),
        ("指背", (Facet::Back, "middle")),
        ("指尖", (Facet::Tips, "tips")),
        ("食指尖", (Facet::Tips, "index")),
        ("食指指尖", (Facet::Tips, "index")),
        ("中指尖", (Facet::Tips, "middle")),
        ("中指指尖", (Facet::Tips, "middle")),
        ("小指尖", (Facet::Tips, "pinky")),
        ("小指指尖", (Facet::Tips, "pinky")),
        ("食、中指指尖", (Facet::Tips, "index")),
        ("食、中指尖", (Facet::Tips, "index")),
        ("食、小指指尖", (Facet::Tips, "index")),
        ("拇、食指指尖", (Facet::Tips, "index")),
        ("拇、中指指尖", (Facet::Tips, "middle")),
        ("拇指尖", (Facet::Web, "thumb")),
        ("拇指指尖", (Facet::Web, "thumb")),
        ("指端", (Facet::Tips, "tips")),
        ("拳面", (Facet::Tips, "middle")),
        ("虎口", (Facet::Web, "palm")),
        ("拳眼", (Facet::Web, "palm")),
        ("小指外侧", (Facet::Edge, "pinky")),
        ("小指侧", (Facet::Edge, "pinky")),
        // 右手背在左手掌心上…: the back of the hand just named.
        ("背", (Facet::Back, "palm")),
    ]) else {
        return false;
    };
    // 指尖左侧贴在嘴唇上: which side of the tip.
    c.eat_any(&["左侧", "右侧", "外侧", "内侧"]);
    // 食指指尖, 食、中指尖: the fingers named are the hand's (their shape, for a hand with none).
    let phrase = &c.s[start..c.pos];
    let phrase = phrase
        .trim_end_matches("左侧")
        .trim_end_matches("右侧")
        .trim_end_matches("外侧")
        .trim_end_matches("内侧");
    let fingers = if phrase.ends_with("指指尖") {
        phrase.strip_suffix("指尖")
    } else if phrase.ends_with("指尖") && phrase != "指尖" {
        phrase.strip_suffix('尖')
    } else {
        None
    };
    if let Some(&(_, _, grip, shape)) = fingers.and_then(|f| HAND_PARTS.iter().find(|p| p.0 == f)) {
        facts.push(Fact::Part {
            contact,
            grip,
            shape,
        });
    }
    c.eat("均");
    c.eat("都");
    c.eat("分别");
    c.eat("稍");
    c.eat("微");
    let at = c.pos;
    if c.eat("向") || c.eat("朝") || c.eat("斜向") || c.eat("朝向") {
        if let Some(d) = direction(c) {
            facts.push(Fact::Facing(facet, d));
            c.eat("斜");
            // 掌心向外一推, 指尖朝前下方移动: the hand moves the way it faces.
            motion_along(c, d, facts, false);
            return true;
        }
        c.pos = at;
    }
    // 掌心朝向一前一后: how the hands stand, said of their palms.
    if c.eat("朝向") || c.eat("朝") {
        if pair(c, facts) {
            return true;
        }
        c.pos = at;
    }
    // Pairs: 掌心相对, 指尖相对…
    let pair = match facet {
        Facet::Palm => c.eat_table(&[
            ("左右相对", Pair::PalmsFacing),
            ("上下相对", Pair::PalmsUpDown),
            ("前后相对", Pair::PalmsFrontBack),
            ("斜相对", Pair::PalmsFacing),
            ("相对", Pair::PalmsFacing),
            ("相贴", Pair::PalmsTogether),
            ("左右相贴", Pair::PalmsTogether),
            ("前后相贴", Pair::PalmsFrontBack),
            ("上下相贴", Pair::PalmsUpDown),
            ("相合", Pair::PalmsTogether),
            ("相向", Pair::PalmsFacing),
        ]),
        Facet::Back => c.eat_table(&[
            ("相对", Pair::BacksFacing),
            ("相贴", Pair::BacksFacing),
            ("前后相贴", Pair::PalmsFrontBack),
            ("相靠", Pair::BacksFacing),
        ]),
        Facet::Tips => c.eat_table(&[
            ("左右相对", Pair::TipsFacing),
            ("上下相对", Pair::TipsFacing),
            ("前后相对", Pair::TipsFacing),
            ("斜相对", Pair::TipsFacing),
            ("斜向相对", Pair::TipsFacing),
            ("相对", Pair::TipsFacing),
            ("相抵", Pair::TipsTouching),
            ("左右相抵", Pair::TipsTouching),
            ("上下相抵", Pair::TipsTouching),
            ("相触", Pair::TipsTouching),
            ("相接", Pair::TipsTouching),
            ("相碰", Pair::TipsTouching),
            ("相挨", Pair::TipsTouching),
            ("相贴", Pair::TipsTouching),
            ("相捏", Pair::TipsTouching),
            ("搭在一起", Pair::TipsTouching),
        ]),
        Facet::Web => c.eat_table(&[
            ("相对", Pair::WebsFacing),
            ("左右相对", Pair::WebsFacing),
            ("相贴", Pair::Meet),
            ("相抵", Pair::Meet),
        ]),
        Facet::Edge => c.eat_table(&[
            ("相贴", Pair::Meet),
            ("相抵", Pair::Meet),
            ("相靠", Pair::Meet),
            ("相挨", Pair::Meet),
        ]),
    };
    if let Some(p) = pair {
        facts.push(Fact::Part {
            contact,
            grip: None,
            shape: None,
        });
        facts.push(Fact::Pair(p));
        if let Some(n) = count(c) {
            facts.push(Fact::Move(Motion::Tap));
            facts.push(Fact::Repeat(n));
        }
        return true;
    }
    // 拇指尖抵于…, 指尖贴于…, 掌心贴于…: the facet is the part that touches; the place
    // reader follows.
    facts.push(Fact::Part {
        contact,
        grip: None,
        shape: None,
    });
    // 掌心贴于胸部, 手背贴于嘴部: the palm faces the body there (or away, for the back).
    if matches!(facet, Facet::Palm | Facet::Back) {
        let ahead = &mut Cur { s: c.s, pos: c.pos };
        if ahead.eat_word(TOUCH_VERBS).is_some() {
            if let Some(t) = place(ahead).and_then(|s| toward_place(s.place)) {
                facts.push(Fact::Facing(facet, t));
            }
        }
    }
    true
}

/// The parts of the hand a clause may speak of (食指抵于…, 手腕贴于…), as contact words, and
/// the shape the fingers hold a place with (拇、食指捏…: a pinch).
const HAND_PARTS: &[(&str, &str, Option<&str>, Option<&str>)] = &[
    (
        "食、中、无名、小指",
        "middle",
        None,
        Some("finger2345-thumbin"),
    ),
    ("食、中、无名指", "middle", None, Some("finger234")),
    ("中、无名、小指", "ring", None, Some("finger345")),
    ("食、中指", "index", None, Some("finger23")),
    ("中、无名指", "middle", None, None),
    ("食、小指", "index", None, Some("horns")),
    (
        "拇、食、中指",
        "index",
        Some("pinch3"),
        Some("thumb-index-middle"),
    ),
    ("拇、中、无名指", "middle", Some("pinch3"), None),
    ("拇、中、无名、小指", "middle", Some("bunch"), None),
    ("拇、食指", "index", Some("pinch"), Some("L")),
    ("拇、中指", "middle", Some("pinch"), None),
    ("拇、小指", "thumb", Some("pinch"), Some("thumb-pinky")),
    ("五指", "middle", Some("bunch"), None),
    ("四指", "middle", None, None),
    ("其他四指", "middle", Some("bunch"), None),
    ("其余四指", "middle", Some("bunch"), None),
    ("拇指背", "thumb", None, None),
    ("拇指", "thumb", None, Some("thumb-out")),
    ("食指外侧", "index", None, None),
    ("食指背", "index", None, None),
    ("食指", "index", None, Some("finger2")),
    ("中指", "middle", None, Some("finger2")),
    ("无名指", "ring", None, None),
    ("小指下缘", "pinky", None, None),
    ("小指", "pinky", None, Some("finger5")),
    ("手腕", "wrist", None, None),
    ("腕部", "wrist", None, None),
    ("掌根", "palm", None, None),
    ("手掌", "palm", None, None),
    ("掌", "palm", None, None),
    ("指背关节", "middle", None, None),
    ("指关节", "middle", None, None),
    ("中节指", "middle", None, None),
    ("关节", "middle", None, None),
];

/// The part of the hand the clause speaks of: 食指 (抵于太阳穴), 手腕 (交叉相搭), 拇、食指 (捏…).
fn hand_part(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("肘部") || c.eat("肘") {
        facts.push(Fact::Part {
            contact: "wrist",
            grip: None,
            shape: None,
        });
        facts.push(Fact::Unexpressed("the elbow as the point that touches"));
        return true;
    }
    let Some(&(w, contact, grip, shape)) = HAND_PARTS
        .iter()
        .filter(|(w, ..)| c.at(w))
        .max_by_key(|(w, ..)| w.len())
    else {
        return false;
    };
    // 手腕转动: the wrist turns (the turn reader's).
    if contact == "wrist"
        && ["转动", "翻转", "转"]
            .iter()
            .any(|t| c.s[c.pos + w.len()..].starts_with(t))
    {
        return false;
    }
    c.pos += w.len();
    c.eat("的");
    facts.push(Fact::Part {
        contact,
        grip,
        shape,
    });
    true
}

fn form(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    // 然后手平伸: the hand itself held so, an open flat hand.
    let hand = c.eat("手");
    match c.eat_table(FORMS) {
        Some(f) => {
            // 竖立起来: becomes upright (a form after another is where the hand turns to).
            c.eat("起来");
            facts.push(Fact::Form(f));
            if hand {
                facts.push(Fact::ToShape("flat"));
            }
            true
        }
        None => false,
    }
}

/// How the two hands stand to each other: 一上一下, 交叉相搭, 相碰….
fn pair(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let Some(p) = c.eat_table(&[
        ("一上一下", Pair::RightAbove),
        ("一高一低", Pair::RightAbove),
        ("上下相叠", Pair::RightAbove),
        ("上下相搭", Pair::RightAbove),
        ("上下相贴", Pair::RightAbove),
        ("一前一后", Pair::RightInFront),
        ("前后相叠", Pair::RightInFront),
        ("前后相贴", Pair::RightInFront),
        ("前后相挨", Pair::RightInFront),
        ("一左一右", Pair::SideBySide),
        ("并排", Pair::SideBySide),
        ("左右并排", Pair::SideBySide),
        ("交叉相搭", Pair::Crossed),
        ("左右交叉", Pair::Crossed),
        ("交叉相叠", Pair::Crossed),
        ("交叉相贴", Pair::Crossed),
        ("交叉相抵", Pair::Crossed),
        ("斜向交叉相搭", Pair::Crossed),
        ("斜向相贴", Pair::Meet),
        ("斜向相抵", Pair::Meet),
        ("交叉", Pair::Crossed),
        ("相搭", Pair::Crossed),
        ("相叠", Pair::Crossed),
        ("合十", Pair::PalmsTogether),
        ("互碰", Pair::Meet),
        ("互拍", Pair::Meet),
        ("互击", Pair::Meet),
        ("对戳", Pair::Meet),
        ("互勾", Pair::Meet),
        ("相碰", Pair::Meet),
        ("相挨", Pair::Meet),
        ("相贴", Pair::Meet),
        ("左右相贴", Pair::Meet),
        ("相抵", Pair::Meet),
        ("左右相抵", Pair::Meet),
        ("上下相抵", Pair::Meet),
        ("相触", Pair::Meet),
        ("靠拢", Pair::Meet),
        ("相靠", Pair::Meet),
        ("靠在一起", Pair::Meet),
        ("合在一起", Pair::Meet),
        ("相握", Pair::Meet),
        ("相互握住", Pair::Meet),
        ("相勾", Pair::Meet),
        ("相互勾住", Pair::Meet),
        ("相互咬住", Pair::Meet),
        ("相套", Pair::Meet),
        ("相互套住", Pair::Meet),
        ("交错相触", Pair::Meet),
        ("斜向相对", Pair::PalmsFacing),
        ("排成一列", Pair::RightInFront),
        ("一前一后排成一列", Pair::RightInFront),
        ("交错相贴", Pair::Meet),
        ("交错相抵", Pair::Meet),
        ("交错相对", Pair::Meet),
        ("左右交错相对", Pair::Meet),
    ]) else {
        return false;
    };
    facts.push(Fact::Pair(p));
    // 互拍手背: whose backs.
    if c.eat("手背") {
        facts.push(Fact::Pair(Pair::BacksFacing));
    }
    // 互碰两下: the hands meet again and again.
    if let Some(n) = count(c) {
        facts.push(Fact::Move(Motion::Tap));
        facts.push(Fact::Repeat(n));
    }
    true
}

/// 搭成“人”字形: the shape the two hands compose.
fn composition(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !(c.eat("搭成“") || c.eat("搭成小“")) {
        return false;
    }
    let rest = c.rest();
    let Some(end) = rest.find('”') else {
        return false;
    };
    let shape = &rest[..end];
    c.pos += end + '”'.len_utf8();
    c.eat("字");
    c.eat("形");
    // …的一部分 after a character: a part of it, which the description cannot compose.
    let partial = c.eat("的一部分");
    facts.push(Fact::Compose(if partial {
        "other"
    } else {
        composed(shape)
    }));
    true
}

fn still(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat_any(&[
        "不动",
        "在下不动",
        "在前不动",
        "在上不动",
        "在后不动",
        "保持不动",
        "停住",
        "停顿",
    ]) {
        facts.push(Fact::Still);
        return true;
    }
    // 在上, 在下: which of two hands is where; the description has the hands near each other.
    if c.eat_word(&["在上", "在下", "在前", "在后", "在内", "在外"])
        .is_some()
    {
        // 在前额: a place, not 在前.
        let at = c.pos;
        let c2 = &mut Cur {
            s: c.s,
            pos: at - "前".len(),
        };
        if place(c2).is_some() {
            return false;
        }
        facts.push(Fact::Pair(Pair::SideBySide));
        return true;
    }
    false
}

/// 面露…的表情: a face of the generator's, or one it has not.
fn face(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("面无表情") || c.eat("屈肘") {
        facts.push(Fact::Note);
        return true;
    }
    if let Some(f) = c.eat_word(&["皱眉", "眉微蹙", "眉头紧皱", "眉头微皱", "蹙眉", "眉紧锁"])
    {
        let _ = f;
        facts.push(Fact::Face("frown"));
        return true;
    }
    if c.eat_any(&["扬眉", "眉毛上扬", "挑眉", "眉上扬"]) {
        facts.push(Fact::Face("brows-up"));
        return true;
    }
    if c.eat_any(&["微笑", "面带微笑", "笑"]) && c.done() {
        facts.push(Fact::Face("smile"));
        return true;
    }
    if !c.eat_any(&[
        "面露",
        "面带",
        "脸露",
        "露出",
        "面部露出",
        "脸上露出",
        "面呈",
    ]) {
        return false;
    }
    c.eat("出");
    if let Some(f) = c.eat_table(FACES) {
        c.eat("的");
        c.eat_any(&["表情", "神情", "神态", "神色", "样子", "之色"]);
        facts.push(Fact::Face(f));
        return true;
    }
    // Another expression: shown as not expressed.
    let rest = c.rest();
    if let Some(end) = ["表情", "神情", "神态", "神色", "之色", "相", "容", "色"]
        .iter()
        .filter_map(|w| rest.find(w).map(|i| i + w.len()))
        .min()
    {
        c.pos += end;
        facts.push(Fact::Unexpressed(OTHER_FACE));
        return true;
    }
    false
}

/// What the head does: 头微低, 头同时微抬, 摇头, 头转正.
fn head(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if let Some(h) = c.eat_table(&[
        ("低头", "forward"),
        ("点头", "nod"),
        ("摇头", "shake"),
        ("仰头", "back"),
        ("抬头", "back"),
        ("扬头", "back"),
        ("歪头", "tilt"),
        ("偏头", "tilt"),
    ]) {
        facts.push(Fact::Head(h));
        count(c);
        return true;
    }
    if !c.eat("头") {
        return false;
    }
    for _ in 0..4 {
        if !c.eat_any(&[
            "同时", "随之", "先", "稍", "微", "略", "再", "部", "也", "跟着", "随意", "轻轻", "轻",
        ]) {
            break;
        }
    }
    let Some(h) = c.eat_table(&[
        ("抬起", "back"),
        ("上抬", "back"),
        ("抬", "back"),
        ("后仰", "back"),
        ("向后仰", "back"),
        ("上仰", "back"),
        ("仰起", "back"),
        ("仰", "back"),
        ("上扬", "back"),
        ("低下", "forward"),
        ("下低", "forward"),
        ("低", "forward"),
        ("前倾", "forward"),
        ("向前倾", "forward"),
        ("向前", "forward"),
        ("垂下", "forward"),
        ("点动", "nod"),
        ("点", "nod"),
        ("左右摇晃", "shake"),
        ("左右摇动", "shake"),
        ("左右晃动", "shake"),
        ("左右转动", "shake"),
        ("摇动", "shake"),
        ("摇", "shake"),
        ("晃动", "shake"),
        ("晃", "shake"),
        ("偏向一侧", "tilt"),
        ("歪向一侧", "tilt"),
        ("歪向一边", "tilt"),
        ("偏向右侧", "tilt"),
        ("偏向左侧", "tilt"),
        ("倾向一侧", "tilt"),
        ("向一侧歪", "tilt"),
        ("歪", "tilt"),
        ("偏", "tilt"),
        ("侧", "tilt"),
        ("转正", "upright"),
        ("复位", "upright"),
        ("还原", "upright"),
    ]) else {
        return false;
    };
    // 头转正 (the head comes back upright) ends a tilt: the part already tilts.
    if h == "upright" {
        facts.push(Fact::Note);
    } else {
        facts.push(Fact::Head(h));
    }
    count(c);
    // 头同时前倾再复位: back upright after.
    let _ = c.eat("再复位") || c.eat("后复位") || c.eat("复位");
    true
}

fn mouth(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let at = c.pos;
    // 口, 嘴 with 同时 / 随之 / 微 before the gesture: 口同时张开, 口微张.
    let lead = c.eat("口") || c.eat("嘴");
    if lead {
        for _ in 0..3 {
            if !c.eat_any(&["同时", "随之", "微", "稍", "也"]) {
                break;
            }
        }
        if let Some(m) = c.eat_table(&[
            ("张开", "open"),
            ("张大", "open"),
            ("张", "open"),
            ("嘬起", "pursed"),
            ("撮起", "pursed"),
            ("噘起", "pursed"),
            ("闭拢", "closed"),
            ("紧闭", "closed"),
            ("闭上", "closed"),
            ("闭", "closed"),
            ("鼓起", "puffed"),
            ("成“O”形", "o"),
            ("成圆形", "o"),
        ]) {
            facts.push(Fact::Mouth(m));
            return true;
        }
        c.pos = at;
    }
    let Some(m) = c.eat_table(&[
        ("张嘴", "open"),
        ("张口", "open"),
        ("嘬嘴", "pursed"),
        ("撮嘴", "pursed"),
        ("噘嘴", "pursed"),
        ("鼓腮", "puffed"),
        ("鼓起腮", "puffed"),
        ("腮部鼓起", "puffed"),
        ("鼓起双腮", "puffed"),
        ("闭嘴", "closed"),
        ("抿嘴", "closed"),
        ("牙关紧咬", "closed"),
        ("咬紧牙关", "closed"),
        ("伸舌", "tongue"),
        ("吐舌", "tongue"),
        ("舌微伸", "tongue"),
        ("舌头伸出", "tongue"),
        ("伸出舌头", "tongue"),
        // The tongue pushing the cheek out: the cheek bulges.
        ("用舌顶起腮部", "puffed"),
        ("舌顶起腮部", "puffed"),
        ("嘴唇鼓起", "pursed"),
        ("口型", "o"),
    ]) else {
        return false;
    };
    facts.push(Fact::Mouth(m));
    true
}

/// What the eyes do: 眼睁大 (wide eyes), 眯眼 (a squint), and what the description has no word
/// for (闭眼, 眨眼, the gaze).
fn eyes(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let lead = c.eat("双眼") || c.eat("两眼") || c.eat("眼睛") || c.eat("眼") || c.eat("左眼");
    if lead {
        c.eat("同时");
        c.eat("随之");
        c.eat("微");
    }
    if lead && c.eat_any(&["睁开", "张开"]) {
        // Open again after closing: the closing is what is not expressed.
        facts.push(Fact::Unexpressed("the eyes closing"));
        return true;
    }
    if c.eat_any(&["睁大眼睛", "睁大", "瞪大", "圆睁", "瞪眼"]) {
        facts.push(Fact::Face("wide-eyes"));
        return true;
    }
    if c.eat_any(&["眯眼", "眯起", "眯", "微闭"]) {
        facts.push(Fact::Face("squint"));
        return true;
    }
    if c.eat_any(&["闭眼", "闭拢", "闭上", "闭合", "闭", "紧闭"]) {
        facts.push(Fact::Unexpressed("the eyes closing"));
        return true;
    }
    if c.eat_any(&["眨眼", "眨动", "眨"]) {
        facts.push(Fact::Unexpressed("a blink"));
        push_count(c, facts);
        return true;
    }
    let gaze = (lead
        && c.eat_any(&[
            "注视",
            "看",
            "向下看",
            "朝左斜视",
            "斜视",
            "上翻",
            "向上看",
            "随之移动",
            "望",
            "朝左看",
            "朝右看",
            "朝上看",
            "朝下看",
            "向上看",
            "向左看",
            "向右看",
            "平视",
            "直视",
            "偷看",
        ]))
        || c.eat_any(&["目光随之移动", "目视", "眼看", "目光", "视线", "目送"]);
    if gaze {
        c.pos = c.s.len();
        facts.push(Fact::Unexpressed("where the eyes look"));
        return true;
    }
    false
}

/// What the body does alongside (身体前倾, 挺胸, 耸肩): the description has no field for it.
fn body(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("挺胸抬头") {
        facts.push(Fact::Head("back"));
        facts.push(Fact::Unexpressed("the body's posture or movement"));
        return true;
    }
    if c.eat_any(&[
        "身体",
        "上身",
        "身子",
        "挺胸",
        "含胸",
        "耸肩",
        "耸鼻",
        "弯腰",
        "肩膀",
        "双肩",
        "左肩随之",
        "右肩随之",
        "肩随之",
        "腰部随之",
        "左腋夹",
        "鼓掌",
        "将鼻子",
        "鼻子",
    ]) {
        c.pos = c.s.len();
        facts.push(Fact::Unexpressed("the body's posture or movement"));
        return true;
    }
    false
}

/// 做写字的动作, 做开合的动作, 嘴做吹气的动作: an action the book names; the few the description
/// can make (the fingers opening and closing, the lips blowing) are made, the rest shown as not
/// expressed.
fn named_action(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let mouth = c.eat("嘴") || c.eat("口");
    if mouth {
        c.eat("同时");
    }
    c.eat("连续");
    if !c.eat("做") {
        return false;
    }
    let rest = c.rest();
    let Some(end) = ["的动作", "动作", "状"]
        .iter()
        .filter_map(|w| rest.find(w).map(|i| i + w.len()))
        .min()
    else {
        return false;
    };
    let what = &rest[..end];
    c.pos += end;
    if what.contains("开合") || what.contains("张合") {
        facts.push(Fact::Flex("bunch"));
    } else if what.contains("吹") {
        facts.push(Fact::Mouth("pursed"));
    } else if mouth {
        facts.push(Fact::Unexpressed("what the mouth does (嘴做…)"));
    } else {
        facts.push(Fact::Unexpressed(NAMED_ACTION));
    }
    true
}

const NAMED_ACTION: &str = "an action the book names but does not describe (做…的动作)";

/// The book's handshapes for the numbers (一手…: 1 the index, 3 the last three fingers, 7 a
/// three-finger pinch, 10 the index and middle crossed), for 打数字“N”的手势.
const NUMBER_SHAPES: &[(&str, &str)] = &[
    ("1", "finger2"),
    ("2", "finger23spread"),
    ("3", "finger345"),
    ("4", "finger2345-thumbin"),
    ("5", "finger2345"),
    ("6", "thumb-pinky"),
    ("7", "pinch3"),
    ("8", "L"),
    ("9", "hook2"),
    ("10", "cross23"),
    ("一", "finger2"),
    ("二", "finger23spread"),
    ("三", "finger345"),
    ("四", "finger2345-thumbin"),
    ("五", "finger2345"),
    ("六", "thumb-pinky"),
    ("七", "pinch3"),
    ("八", "L"),
    ("九", "hook2"),
    ("十", "cross23"),
];

/// 打数字“九”的手势: the number's handshape; several (“1、2、3、4”), the first, then the rest
/// not expressed.
fn number_shape(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("依次");
    c.eat("连续");
    if !(c.eat("打数字“") || c.eat("打相应的数字“")) {
        return false;
    }
    let rest = c.rest();
    let Some(end) = rest.find('”') else {
        return false;
    };
    let numbers: Vec<&str> = rest[..end].split('、').collect();
    let Some(&(_, first)) = NUMBER_SHAPES.iter().find(|(n, _)| *n == numbers[0]) else {
        return false;
    };
    c.pos += end + '”'.len_utf8();
    c.eat("的手势");
    c.eat("手势");
    c.eat("的指式");
    facts.push(Fact::Shape(first));
    if numbers.len() > 1 {
        facts.push(Fact::Unexpressed("several handshapes one after another"));
    }
    true
}

/// 变为掌心向外, 翻转为指尖朝上: the wrist turns the hand into the facing that follows.
fn becomes(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !c.eat_any(&["变为", "变成", "转为", "翻转为", "翻转成"]) {
        return false;
    }
    let n = facts.len();
    if !facet(c, facts) || !facts[n..].iter().any(|f| matches!(f, Fact::Facing(..))) {
        return false;
    }
    facts.insert(n, Fact::Turn);
    true
}

/// 成“”形 after a movement (再折而下移成“”形): the figure the path draws, which the movements
/// give; a note.
fn path_figure(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !c.eat("成") || !(c.eat_quoted() || c.eat("三角形") || c.eat("方形")) {
        return false;
    }
    c.eat("形");
    if !facts.iter().any(|f| matches!(f, Fact::Move(_))) {
        return false;
    }
    facts.push(Fact::Note);
    true
}

/// 叉腰: the hand on the hip.
fn on_hip(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !c.eat("叉腰") {
        return false;
    }
    facts.push(Fact::Place {
        place: "side",
        touch: true,
    });
    true
}

/// 书空“人”: a character written in the air; the description cannot draw it.
fn written(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !(c.eat("书空") || c.eat("书写") || c.eat("写") || c.eat("划一个“") || c.eat("划“"))
    {
        return false;
    }
    c.pos = c.s.len();
    facts.push(Fact::Unexpressed(
        "a character or a figure drawn in the air",
    ));
    true
}

/// 幅度要大些, 动作幅度稍大, 大幅度: how big the movement is.
fn size(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("少许") {
        facts.push(Fact::Size(Extent::Small));
        return true;
    }
    c.eat("动作");
    c.eat("的");
    if !(c.eat("幅度") || c.at("大幅度") || c.at("要大")) {
        return false;
    }
    c.eat("大幅度");
    c.eat("要");
    c.eat("稍");
    c.eat("略");
    let e = if c.eat("大") {
        Extent::Large
    } else if c.eat("小") {
        Extent::Small
    } else {
        return false;
    };
    c.eat("些");
    c.eat("一些");
    c.eat("而快");
    facts.push(Fact::Size(e));
    true
}

/// 相距窄些, 相距约2厘米: how far apart the hands are; the description has no field for it.
fn spacing(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !(c.eat("相距") || c.eat("间距") || c.eat("距离")) {
        return false;
    }
    c.pos = c.s.len();
    facts.push(Fact::Unexpressed("how far apart the hands are"));
    true
}

/// 快速, 缓慢, 动作迅猛: how fast.
fn speed(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("动作");
    c.eat("要");
    if let Some(s) = c.eat_table(SPEED_WORDS) {
        facts.push(Fact::Speed(s));
        return true;
    }
    if c.eat_any(&["迅猛", "猛而急", "快而有力", "要快", "快"]) {
        facts.push(Fact::Speed(Speed::Fast));
        return true;
    }
    false
}

/// 重复一次, 再重复两次: the movement once more.
fn repeat_more(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !c.eat("重复") {
        return false;
    }
    let n = count(c).unwrap_or(1);
    c.eat("动作");
    facts.push(Fact::RepeatMore(n.max(1)));
    true
}

/// 互换位置: the hands pass each other into each other's place.
fn swap(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("左右");
    c.eat("上下");
    c.eat("前后");
    let Some(w) = c.eat_word(&[
        "互换位置",
        "交换位置",
        "互换",
        "交换",
        "交错移动",
        "交叉移动",
    ]) else {
        return false;
    };
    // 交错移动 (moving past each other): the hands, moving as said, cross.
    if w.starts_with('交')
        && w.ends_with("移动")
        && facts.iter().any(|f| matches!(f, Fact::Move(_)))
    {
        facts.push(Fact::Pair(Pair::Crossed));
        return true;
    }
    facts.push(Fact::Swap);
    push_count(c, facts);
    true
}

/// 分开, 打开, 分开并张开五指: the hands part (or one hand's fingers open).
fn apart(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("左右");
    c.eat("向两侧");
    c.eat("稍");
    c.eat("微");
    if !c.eat_any(&["分开", "打开", "拉开", "离开", "散开", "分离"]) {
        return false;
    }
    facts.push(Fact::Apart);
    push_count(c, facts);
    true
}

/// Changes of the hand's shape: 撮合, 张开, 握拳, 伸出食指.
fn shape_change(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("突然");
    c.eat("同时");
    c.eat("变为");
    c.eat("变成");
    // 拇、食指张开 (the fingers just named): those two open.
    let part_grip = facts.iter().rev().find_map(|f| match f {
        Fact::Part { grip, .. } => Some(*grip),
        _ => None,
    });
    let Some(shape) = c.eat_table(&[
        ("撮合", "bunch"),
        ("收拢", "bunch"),
        ("撮合五指", "bunch"),
        ("撮合成尖形", "bunch"),
        ("张开五指", "finger2345"),
        ("五指张开", "finger2345"),
        ("五指同时张开", "finger2345"),
        ("五指撮合", "bunch"),
        ("五指握拳", "fist"),
        ("五指并拢", "flat"),
        ("五指同时并拢", "flat"),
        ("五指弯曲", "claw"),
        ("张开", "finger2345"),
        ("握拳", "fist"),
        ("攥拳", "fist"),
        ("并拢", "flat"),
        ("伸直", "flat"),
        ("手平伸", "flat"),
        ("伸出食、中指", "finger23spread"),
        ("伸出食指", "finger2"),
        ("伸出拇指", "thumb-out"),
        ("弹出拇指", "thumb-out"),
        ("伸出小指", "finger5"),
        ("伸出拇、小指", "thumb-pinky"),
        ("伸出拇、食指", "L"),
        ("伸出食、中、无名、小指", "finger2345-thumbin"),
        ("伸出中、无名、小指", "finger345"),
        ("伸出食、中、无名指", "finger234"),
        ("伸开", "finger2345"),
        ("缩回食、中指", "fist"),
        ("缩回食指", "fist"),
        ("缩回", "fist"),
        ("松开", "finger2345"),
        ("蜷曲", "claw"),
    ]) else {
        return false;
    };
    let shape = match (shape, part_grip.flatten()) {
        ("finger2345", Some("pinch")) if c.s[..c.pos].ends_with("张开") => "c-index",
        _ => shape,
    };
    facts.push(Fact::ToShape(shape));
    push_count(c, facts);
    true
}

fn flex(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("五指交替点动") || c.eat("交替点动手指") || c.eat("手指交替点动") {
        facts.push(Fact::Wiggle);
        push_count(c, facts);
        return true;
    }
    c.eat("边");
    c.eat("连续");
    c.eat("做");
    if !c.at("微曲") {
        c.eat("微");
    }
    c.eat("轻");
    let Some(flex) = c.eat_table(&[
        ("一张一合", "bunch"),
        ("开合", "bunch"),
        ("张合", "bunch"),
        ("开合的动作", "bunch"),
        ("捏动", "pinch"),
        ("捏", "pinch"),
        ("弯动", "bend"),
        ("屈动", "bend"),
        ("弯曲", "bent"),
        ("微曲", "bent"),
        ("勾动", "bend"),
        ("抓动", "bend"),
        ("弯回", "bent"),
        ("抓", "bend"),
        ("挠", "bend"),
        ("夹动", "bend"),
        ("一夹", "bend"),
    ]) else {
        return false;
    };
    // 弯动成“”形: the shape bent into, as the book draws it.
    if c.eat("成") {
        c.eat_quoted();
        c.eat("形");
    }
    facts.push(Fact::Flex(flex));
    push_count(c, facts);
    true
}

/// 弹动两下, 弹开 (after a pinch): the fingers flick open.
fn flick(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("微");
    if !c.eat_any(&["弹动", "弹开", "弹出", "弹"]) {
        return false;
    }
    let n = count(c);
    if !c.done() && !c.at("边") && !c.at("，") {
        return false;
    }
    facts.push(Fact::Flex("open"));
    if let Some(n) = n {
        facts.push(Fact::Repeat(n));
    }
    true
}

fn wiggle(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    // A thumb stroking (划) along the index: the thumb rubs along it.
    if c.eat("拇指在食指") {
        c.eat_any(&["中部", "上", "侧", "根部"]);
        if c.eat_any(&["划", "搓", "捻", "蹭"]) {
            facts.push(Fact::Wiggle);
            count(c);
            return true;
        }
        return false;
    }
    if !c.eat_any(&[
        "互捻",
        "捻动",
        "捻",
        "搓动手指",
        "抖动手指",
        "手指抖动",
        "交替抖动",
        "颤动",
        "抖动",
        "微抖",
        "抖",
        "交替弯动",
    ]) {
        return false;
    }
    facts.push(Fact::Wiggle);
    push_count(c, facts);
    true
}

/// The wrist turns: 翻转, 转腕, 转动手腕, 微转两下; 翻转为掌心向上 (the facing it ends in
/// follows).
fn turn(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("微");
    c.eat("边");
    // 转动 alone is a circle (在前额转动两下: the drawings circle); 转, 微转 a twist.
    if (c.at("转动") && !c.at("转动手腕") && !c.at("转动180度") && !c.at("转动90度"))
        || c.at("转圈")
    {
        return false;
    }
    let turned = c.eat_any(&[
        "翻转",
        "翻动",
        "转腕",
        "翻腕",
        "手腕转动",
        "手腕翻转",
        "腕部翻转",
        "转动手腕",
        "腕部转动",
        "转动",
        "转",
        "一转",
        "拧动",
        "扭动",
        "拧",
        "扭",
        "钻动",
    ]);
    if !turned {
        return false;
    }
    c.eat("手腕");
    let n = count(c);
    // 转动180度, 转动90度: a turn; how far is the facing that follows.
    let _ = c.eat_any(&["180度", "90度", "一百八十度", "九十度", "少许"]);
    c.eat("为");
    c.eat("成");
    facts.push(Fact::Turn);
    if let Some(n) = n {
        facts.push(Fact::Repeat(n));
    }
    true
}

fn together(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("同时") || c.eat("一起") || c.eat("一齐") {
        facts.push(Fact::Together);
        return true;
    }
    false
}

fn alternating(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if c.eat("交替") || c.eat("轮流") || c.eat("反向") || c.eat("向相反方向") {
        facts.push(Fact::Alternating);
        return true;
    }
    false
}

/// To and fro: 左右晃动几下, 上下移动, 前后转动两下 (a circle about the left-right axis).
fn to_and_fro(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat("分别");
    c.eat("向");
    let Some(axis) = c.eat_table(&[
        ("左右", Dir::LEFT),
        ("上下", Dir::UP),
        ("前后", Dir::OUT),
        ("来回", Dir::LEFT),
        ("里外", Dir::OUT),
        ("内外", Dir::OUT),
    ]) else {
        return false;
    };
    c.eat("方向");
    c.eat("来回");
    if c.eat("交替") || c.eat("反向") {
        facts.push(Fact::Alternating);
    }
    c.eat("随意");
    let small = c.eat_any(SMALL_WORDS);
    let _ = small;
    if c.eat_word(&[
        "晃动", "摆动", "移动", "抖动", "颤动", "摇动", "扇动", "挥动", "拉动", "动", "摇", "晃",
        "移", "划动", "搓动", "搓", "拨动", "甩动", "微动", "摆", "扇", "划", "擦", "擦动", "蹭",
        "蹭动", "揉动", "揉", "拉", "推动", "推", "挥", "甩", "滑动", "碰", "互碰", "点动", "颠动",
        "跳动", "弹动", "敲", "拍", "拍打",
    ])
    .is_some()
    {
        facts.push(Fact::Move(Motion::Shake(axis)));
        push_count(c, facts);
        return true;
    }
    if c.eat("转动") || c.eat("转") || c.eat("翻转") || c.eat("拧动") {
        facts.push(Fact::Move(Motion::Circle(
            if axis == Dir::OUT {
                Dir::LEFT
            } else {
                Dir::OUT
            },
            Extent::Small,
        )));
        push_count(c, facts);
        return true;
    }
    false
}

/// Circles: 顺时针转动一圈, 转动两圈, 划一大圈, 在头上方转动一圈.
fn circle(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let clockwise = if c.eat("顺时针") {
        Some(true)
    } else if c.eat("逆时针") {
        Some(false)
    } else {
        None
    };
    if c.eat("交替") {
        facts.push(Fact::Alternating);
    }
    let level = c.eat("平行") || c.eat("水平") || c.eat("平面");
    let _vertical = c.eat("垂直") || c.eat("立圆");
    if c.eat("交替") {
        facts.push(Fact::Alternating);
    }
    c.eat_any(SMALL_WORDS);
    // 绕脸部转动一圈, 沿嘴部转动一圈: round the place, a circle its size.
    let around = c.eat("绕") || c.eat("围绕") || c.eat("沿");
    if around {
        // 绕脸部…, or 在左手食指上绕两圈: round where the hand is.
        if let Some(s) = place(c) {
            push_spot(facts, s, false, false);
        } else if !c
            .rest()
            .starts_with(|ch: char| "一两二三几圈转".contains(ch))
        {
            return false;
        }
        c.eat("着");
    }
    let half = c.rest().contains("半圈");
    let drawn = c.eat("划一") || c.eat("划") || c.eat("绕一") || c.eat("转一");
    let extent = if c.eat("大圈") || c.eat("个大圈") {
        Some(Extent::Large)
    } else if c.eat("小圈") || c.eat("个小圈") {
        Some(Extent::Small)
    } else if c.eat("圈") || c.eat("个圈") {
        Some(Extent::Medium)
    } else {
        None
    };
    let turned = extent.is_some()
        || (around
            && c.rest().starts_with(|ch: char| "一两二三几".contains(ch))
            && c.rest().contains('圈'))
        || c.eat("转动")
        || c.eat("绕动")
        || c.eat("绕圈")
        || c.eat("转圈")
        || c.eat("划圈")
        || c.eat("画圈")
        || c.eat("绕")
        || (clockwise.is_some() && (c.eat("转") || c.eat("划") || c.eat("旋转")))
        || (drawn && c.eat("圆"));
    if !turned {
        return false;
    }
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
    // 一小圈, 一大圈 after 转动.
    let extent = extent.unwrap_or(if c.eat("一大圈") {
        Extent::Large
    } else if c.eat("一小圈") || c.eat("小圈") {
        Extent::Small
    } else if around {
        Extent::Medium
    } else {
        Extent::Small
    });
    if half {
        c.eat("半圈");
        facts.push(Fact::Move(Motion::Arc(Toward::MIDLINE, Extent::Medium)));
    } else {
        facts.push(Fact::Move(Motion::Circle(axis, extent)));
        if let Some(n) = n.filter(|n| *n > 1) {
            facts.push(Fact::Repeat(n));
        }
    }
    true
}

/// A path's shape without a direction (做弧形移动, 做曲线形移动, 做波纹状移动): an arc, or a wave
/// the description cannot draw.
fn path_shape(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let Some(kind) = path_kind(c) else {
        return false;
    };
    let _ = c.eat_word(MOVE_VERBS);
    let m = match kind {
        PathKind::Arc(e) => Motion::Arc(Toward::Abs(Dir::OUT), e),
        PathKind::Wave(e) => {
            facts.push(Fact::Unexpressed(WAVE));
            Motion::Straight(Toward::Abs(Dir::OUT), e)
        }
    };
    // No direction: the arc goes where the sign's other words say (an end place), else out.
    facts.push(Fact::Move(m));
    push_count(c, facts);
    true
}

const WAVE: &str = "a wavy or zigzag path (波纹, 起伏, 折线)";

#[derive(Clone, Copy)]
enum PathKind {
    Arc(Extent),
    Wave(Extent),
}

/// 做弧形, 呈弧形, 做曲线形, 做大范围的弧形, 做起伏状 before a movement verb.
fn path_kind(c: &mut Cur) -> Option<PathKind> {
    let at = c.pos;
    c.eat("做");
    c.eat("呈");
    c.eat("成");
    let big = c.eat("大范围的") || c.eat("大的") || c.eat("大");
    let e = if big { Extent::Large } else { Extent::Medium };
    if c.eat_any(&["弧形", "弧线", "曲线形", "曲线", "半圆形", "弧"]) {
        return Some(PathKind::Arc(e));
    }
    if c.eat_any(&[
        "波纹状",
        "波浪形",
        "波浪状",
        "起伏状",
        "折线形",
        "“S”形",
        "“之”字形",
        "螺旋形",
        "曲折",
    ]) {
        return Some(PathKind::Wave(e));
    }
    c.pos = at;
    None
}

/// What follows a direction (向前…, 从上向下…): the movement made that way, with its path's
/// shape (做弧形), its size (微, 一顿), its count and the place it goes to; a turn of the wrist
/// (向下转腕) or a bend of the fingers (向内弯动) that way. False when no verb follows.
fn motion_tail(c: &mut Cur, d: Toward, facts: &mut Vec<Fact>) -> bool {
    motion_along(c, d, facts, true)
}

/// [`motion_tail`]; `turns` false after a facing (掌心向外翻转: the turn is not toward it).
fn motion_along(c: &mut Cur, d: Toward, facts: &mut Vec<Fact>, turns: bool) -> bool {
    let at = c.pos;
    let n0 = facts.len();
    if let Some(s) = c.eat_table(SPEED_WORDS) {
        facts.push(Fact::Speed(s));
    }
    c.eat("用力");
    c.eat("随意");
    let stutter = c.eat("一顿一顿");
    // 指尖朝下划一大圈: a circle, the circle reader's.
    if ["划一", "划圈", "划个", "转动", "绕", "转圈"]
        .iter()
        .any(|w| c.at(w) && c.rest().contains('圈'))
    {
        c.pos = at;
        facts.truncate(n0);
        return false;
    }
    let kind = path_kind(c);
    let small = c.eat_any(SMALL_WORDS);
    if kind.is_none() && turns {
        if c.eat_word(TURN_VERBS).is_some() {
            c.eat("手腕");
            let n = count(c);
            c.eat_any(&["180度", "90度", "少许"]);
            facts.push(Fact::TurnToward(d));
            if let Some(n) = n {
                facts.push(Fact::Repeat(n));
            }
            return true;
        }
        if c.eat_word(FLEX_VERBS).is_some() {
            if c.eat("成") {
                c.eat_quoted();
                c.eat("形");
            }
            facts.push(Fact::Bend(d));
            push_count(c, facts);
            return true;
        }
    }
    let verb_at = c.pos;
    // 向前贴向左手掌心: the way, then the place it goes to.
    if kind.is_none() && c.eat_word(PATH_VERBS).is_some() {
        if let Some(s) = place(c) {
            facts.push(Fact::Move(Motion::Straight(d, Extent::Medium)));
            push_spot(facts, s, true, true);
            push_count(c, facts);
            return true;
        }
        c.pos = verb_at;
    }
    let short = c.eat("一") && c.eat_word(SHORT_VERBS).is_some();
    if !short {
        c.pos = verb_at;
    }
    let verb = if short {
        Some("一")
    } else {
        c.eat_word(MOVE_VERBS)
    };
    // 向下点动, 向前碰一下左手: a short stroke that way, onto the place if one follows.
    let tap = verb.is_none() && kind.is_none() && c.eat_word(TAP_VERBS).is_some();
    if verb.is_none() && kind.is_none() && !tap && !stutter {
        c.pos = at;
        facts.truncate(n0);
        return false;
    }
    let rest = c.rest();
    let big = rest.contains("幅度要大") || rest.contains("大幅度") || rest.contains("较长距离");
    let extent = match kind {
        Some(PathKind::Arc(e) | PathKind::Wave(e)) if e == Extent::Large => Extent::Large,
        _ if big => Extent::Large,
        _ if small || short || tap || stutter => Extent::Small,
        _ => Extent::Medium,
    };
    // 向下晃动, 向前扇动: to and fro that way.
    let to_and_fro = matches!(
        verb,
        Some("晃动" | "晃" | "摆动" | "摆" | "扇动" | "扇" | "颠动" | "摇动")
    );
    let m = match kind {
        Some(PathKind::Arc(_)) => Motion::Arc(d, extent),
        Some(PathKind::Wave(_)) => {
            facts.push(Fact::Unexpressed(WAVE));
            Motion::Straight(d, extent)
        }
        None => match d {
            Toward::Abs(a) if to_and_fro => Motion::Shake(a),
            _ => Motion::Straight(d, extent),
        },
    };
    facts.push(Fact::Move(m));
    let stutter = stutter || c.eat("一顿一顿");
    let _ = c.eat_word(MOVE_VERBS);
    // 向上移动少许: a little way.
    if c.eat_any(&["少许距离", "少许", "一点"]) {
        if let Some(Fact::Move(Motion::Straight(_, e) | Motion::Arc(_, e))) = facts.last_mut() {
            *e = Extent::Small;
        }
    }
    c.eat_any(&["一段距离", "较长距离"]);
    // 一顿一顿移动几下: the count says how often; 一顿一顿 alone, twice.
    match count(c) {
        Some(n) => facts.push(Fact::Repeat(n)),
        None if stutter => facts.push(Fact::Repeat(2)),
        None => {}
    }
    // Where it goes: 移至左手掌心, 移过头顶, 碰一下左手.
    let before = c.pos;
    let through = c.eat("过") || c.eat("到") || c.eat("至") || c.eat("向");
    match place(c) {
        Some(s) if tap => push_spot(facts, s, true, false),
        Some(s) => push_spot(facts, s, !through || s.place.starts_with("other-"), true),
        None => c.pos = before,
    }
    if c.pos > before {
        c.eat("方向");
        push_count(c, facts);
    }
    true
}

/// From … to …: 从上向下移动, 从两侧向中间移动, 从左手腕处向后移动, 自右嘴角划向…, 沿左手背向上.
fn from_to(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let along = c.at("沿");
    if !(c.eat("从") || c.eat("自") || c.eat("由") || c.eat("沿着") || c.eat("沿") || c.eat("顺"))
    {
        return false;
    }
    let from_place = place(c);
    let from_dir = if from_place.is_none() {
        direction(c)
    } else {
        None
    };
    if from_place.is_none() && from_dir.is_none() {
        return false;
    }
    c.eat("处");
    c.eat("开始");
    c.eat("内");
    if let Some(s) = from_place {
        push_spot(facts, s, s.place.starts_with("other-") || along, false);
    }
    // 从左手虎口内抽出, 从嘴前伸出: out of the place, its way not said.
    if from_place.is_some() {
        c.eat_any(SMALL_WORDS);
        if let Some(s) = c.eat_table(SPEED_WORDS) {
            facts.push(Fact::Speed(s));
        }
        if c.eat_any(&[
            "抽出", "拔出", "移出", "伸出", "钻出", "移开", "离开", "拉出", "滑出", "出来", "出",
        ]) {
            facts.push(Fact::Move(Motion::Away(Extent::Medium)));
            push_count(c, facts);
            return true;
        }
    }
    let to_at = c.pos;
    let to = c.eat("向")
        || c.eat("到")
        || c.eat("至")
        || c.eat("往")
        || c.eat("朝")
        || c.at("移向")
        || c.at("移至")
        || c.at("划向")
        || c.at("划至")
        || c.at("移到");
    if to {
        c.eat_any(&["移向", "移至", "划向", "划至", "移到"]);
        if let Some(s) = place(c) {
            c.eat("方向");
            push_spot(facts, s, true, true);
            // 从…向…做弧形移动: the path's shape.
            if let Some(kind) = path_kind(c) {
                if let PathKind::Wave(_) = kind {
                    facts.push(Fact::Unexpressed(WAVE));
                } else {
                    facts.push(Fact::Move(Motion::Arc(
                        Toward::Abs(Dir::UP),
                        Extent::Medium,
                    )));
                }
            }
            c.eat_any(SMALL_WORDS);
            let _ = c.eat_word(MOVE_VERBS);
            push_count(c, facts);
            return true;
        }
        if let Some(d) = direction(c) {
            if !motion_tail(c, d, facts) {
                facts.push(Fact::Move(Motion::Straight(d, Extent::Medium)));
            }
            return true;
        }
        if let Some(from) = from_dir {
            // 从上向… with an end not read: the start's opposite.
            c.pos = to_at;
            facts.push(Fact::Move(Motion::Straight(
                from.opposite(),
                Extent::Medium,
            )));
            return true;
        }
        return false;
    }
    if let Some(from) = from_dir {
        if !motion_tail(c, from.opposite(), facts) {
            facts.push(Fact::Move(Motion::Straight(
                from.opposite(),
                Extent::Medium,
            )));
        }
        return true;
    }
    // 从左手腕处 (a place, then another reader): the movement starts there.
    true
}

/// Toward a direction or a place with a verb: 向前移动, 向下一顿, 向前做弧形移动, 朝前额按动两下.
fn toward(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !(c.eat("向") || c.eat("朝") || c.eat("往") || c.eat("冲")) {
        return false;
    }
    if let Some(s) = place(c) {
        c.eat("方向");
        c.eat_any(SMALL_WORDS);
        if let Some(kind) = path_kind(c) {
            if let PathKind::Wave(_) = kind {
                facts.push(Fact::Unexpressed(WAVE));
            } else {
                facts.push(Fact::Move(Motion::Arc(
                    Toward::Abs(Dir::UP),
                    Extent::Medium,
                )));
            }
        }
        // 指尖朝颏部: the fingertips point at the place.
        if let Some(Fact::Part { contact, .. }) = facts.last() {
            if *contact == "tips" || *contact == "index" || *contact == "middle" {
                if let Some(t) = toward_place(s.place) {
                    facts.push(Fact::Facing(Facet::Tips, t));
                }
            }
        }
        // 朝前额按动两下, 朝颏部点两下: taps there.
        let verb_at = c.pos;
        if c.eat_any(&["点动", "按动", "碰动", "拍动", "敲动"])
            || (c.eat_word(TAP_VERBS).is_some() && !c.at("动"))
        {
            facts.push(Fact::Move(Motion::Tap));
            push_spot(facts, s, true, false);
            facts.push(Fact::Repeat(count(c).unwrap_or(1)));
            return true;
        }
        c.pos = verb_at;
        let short = c.eat("一") && c.eat_word(SHORT_VERBS).is_some();
        let _ = short || c.eat_word(MOVE_VERBS).is_some();
        push_spot(facts, s, true, true);
        push_count(c, facts);
        return true;
    }
    let Some(d) = direction(c) else {
        return false;
    };
    if motion_tail(c, d, facts) {
        return true;
    }
    // 向前 alone (after a facing or a form): a short movement that way.
    facts.push(Fact::Move(Motion::Straight(d, Extent::Small)));
    true
}

/// Which way fingertips point at a place on the body (指尖朝颏部): in at the face and the
/// trunk, toward the midline at the side of the head, down onto the head.
pub fn toward_place(place: &str) -> Option<Toward> {
    match place {
        "head-top" => Some(Toward::Abs(Dir::DOWN)),
        "ear" | "earlobe" | "shoulder" | "side" => Some(Toward::MIDLINE),
        "forehead" | "eyes" | "nose" | "mouth" | "chin" | "cheek" | "neck" | "chest" | "belly" => {
            Some(Toward::Abs(Dir::IN))
        }
        _ => None,
    }
}

/// Fingers taking hold of a place: 拇、食指捏一下耳垂, 捏住左手中指尖, 握住左手腕.
fn grip(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    // The fingers the clause named that hold (其他四指…与拇指捏合: all five).
    let part_grip = facts.iter().rev().find_map(|f| match f {
        Fact::Part { grip: Some(g), .. } => Some(Some(*g)),
        _ => None,
    });
    c.eat_any(SMALL_WORDS);
    c.eat("用力");
    // 拇、中指先相捏, 然后相捏: the fingers close into the pinch (the hand's shape, or the one it
    // changes into).
    if c.eat_any(&["相捏", "捏合", "捏在一起", "相互捏合"]) {
        let shape = part_grip.flatten().unwrap_or("pinch");
        match count(c) {
            Some(n) => {
                facts.push(Fact::Flex("pinch"));
                facts.push(Fact::Repeat(n));
            }
            None => facts.push(Fact::Grip(shape)),
        }
        return true;
    }
    let Some(default) = c.eat_table(GRIP_VERBS) else {
        return false;
    };
    let n = count(c);
    let spot = place(c);
    let n = n.or_else(|| count(c));
    let shape = part_grip.flatten().or(default);
    match spot {
        Some(s) => {
            if let Some(g) = shape {
                facts.push(Fact::Grip(g));
            }
            push_spot(facts, s, true, false);
            if let Some(n) = n.filter(|n| *n > 1) {
                facts.push(Fact::Repeat(n));
            }
            true
        }
        // 捏几下: the fingers pinch, again and again.
        None if n.is_some() => {
            facts.push(Fact::Flex("pinch"));
            facts.push(Fact::Repeat(n.unwrap_or(1)));
            true
        }
        None => false,
    }
}

/// Verbs that take the hand to a place: 按向前额, 插入左手虎口内, 移至胸部.
fn path_to(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat_any(SMALL_WORDS);
    c.eat("用力");
    if c.eat_word(PATH_VERBS).is_none() {
        return false;
    }
    let Some(s) = place(c) else {
        return false;
    };
    push_spot(facts, s, true, true);
    push_count(c, facts);
    true
}

/// Places with a verb: 置于前额, 贴于胸部, 抵于太阳穴, 在左手掌心上.
fn place_with_verb(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let Some(verb) = c.eat_word(TOUCH_VERBS).or_else(|| c.eat_word(AT_VERBS)) else {
        return false;
    };
    let Some(s) = place(c) else {
        return false;
    };
    let touch = TOUCH_VERBS.contains(&verb) || verb.starts_with('沿');
    push_spot(facts, s, touch, false);
    true
}

/// Taps: 点两下太阳穴, 碰一下左手拇指, 拍一下胸部, 在左手背上敲两下.
fn tap(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    c.eat_any(SMALL_WORDS);
    c.eat("用力");
    c.eat("随意");
    c.eat("连");
    let Some(verb) = c.eat_word(TAP_VERBS) else {
        return false;
    };
    let stroke = STROKE_VERBS.contains(&verb);
    c.eat("动");
    c.eat("击");
    let n = count(c);
    let p = place(c);
    let n = n.or_else(|| count(c));
    if n.is_none() && p.is_none() {
        return false;
    }
    facts.push(Fact::Move(if stroke {
        Motion::Stroke
    } else {
        Motion::Tap
    }));
    if let Some(s) = p {
        push_spot(facts, s, true, false);
    }
    facts.push(Fact::Repeat(n.unwrap_or(1)));
    true
}

/// Verbs of [`TAP_VERBS`] that stroke along the place rather than onto it.
const STROKE_VERBS: &[&str] = &["划", "刮", "擦", "抹", "捋", "蹭", "揉", "摸", "抚摸", "挠"];

/// 指一下自己, 指向对方, 指向侧方第三者: the finger points there (and moves a little that way).
fn point(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    if !c.eat_any(&["指一下", "指向", "一指", "指着", "指指"]) {
        // 食指指腮部: 指 with the place.
        let at = c.pos;
        if !(c.eat("指") && place(c).is_some()) {
            return false;
        }
        c.pos = at + "指".len();
    }
    if c.eat("自己") || c.eat("胸部") || c.eat("自身") {
        c.eat("胸部");
        facts.push(Fact::Facing(Facet::Tips, Toward::Abs(Dir::IN)));
        facts.push(Fact::Place {
            place: "chest",
            touch: false,
        });
        facts.push(Fact::Move(Motion::Tap));
    } else if let Some(s) = place(c) {
        if let Some(t) = toward_place(s.place) {
            facts.push(Fact::Facing(Facet::Tips, t));
        }
        push_spot(facts, s, false, false);
        facts.push(Fact::Move(Motion::Tap));
    } else if let Some(d) = direction(c) {
        facts.push(Fact::Facing(Facet::Tips, d));
        facts.push(Fact::Move(Motion::Straight(d, Extent::Small)));
    } else {
        facts.push(Fact::Facing(Facet::Tips, Toward::Abs(Dir::OUT)));
        facts.push(Fact::Move(Motion::Straight(
            Toward::Abs(Dir::OUT),
            Extent::Small,
        )));
    }
    // 侧方第三者, 对方: who is pointed at.
    c.eat_word(&[
        "第三者",
        "对方",
        "某处",
        "某人",
        "他人",
        "别人",
        "远处",
        "某一方向",
        "某物",
    ]);
    push_count(c, facts);
    true
}

/// A bare place (胸前, 嘴部…): where the hand is.
fn bare_place(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let Some(s) = place(c) else {
        return false;
    };
    c.eat("前");
    push_spot(facts, s, false, false);
    true
}

/// Verbs with no direction before them, and the way each goes: 上举, 下移, 一抹 (a wipe to the
/// hand's side), 点动两下, 晃动几下.
const BARE_VERBS: &[(&str, BareMove)] = &[
    ("上举", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("举起", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("上移", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("上升", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("升起", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("抬起", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("抬高", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("跳起", BareMove::Go(Toward::Abs(Dir::UP), Extent::Medium)),
    ("弹起", BareMove::Go(Toward::Abs(Dir::UP), Extent::Small)),
    ("一提", BareMove::Go(Toward::Abs(Dir::UP), Extent::Small)),
    ("一挑", BareMove::Go(Toward::Abs(Dir::UP), Extent::Small)),
    ("一翘", BareMove::Go(Toward::Abs(Dir::UP), Extent::Small)),
    ("一抬", BareMove::Go(Toward::Abs(Dir::UP), Extent::Small)),
    ("一举", BareMove::Go(Toward::Abs(Dir::UP), Extent::Small)),
    ("下移", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Medium)),
    ("下降", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Medium)),
    ("落下", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Medium)),
    ("垂下", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Medium)),
    ("倒下", BareMove::Fall),
    ("下压", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("一按", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("一压", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("一沉", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("一切", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("一插", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    (
        "一顿一顿",
        BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small),
    ),
    ("一顿", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("顿", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("按动", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("前移", BareMove::Go(Toward::Abs(Dir::OUT), Extent::Medium)),
    ("推出", BareMove::Go(Toward::Abs(Dir::OUT), Extent::Medium)),
    ("一推", BareMove::Go(Toward::Abs(Dir::OUT), Extent::Small)),
    ("伸出", BareMove::Go(Toward::Abs(Dir::OUT), Extent::Medium)),
    ("一伸", BareMove::Go(Toward::Abs(Dir::OUT), Extent::Small)),
    ("后移", BareMove::Go(Toward::Abs(Dir::IN), Extent::Medium)),
    ("收回", BareMove::Go(Toward::Abs(Dir::IN), Extent::Medium)),
    ("拉回", BareMove::Go(Toward::Abs(Dir::IN), Extent::Medium)),
    ("一拉", BareMove::Go(Toward::Abs(Dir::IN), Extent::Small)),
    ("一抹", BareMove::Go(Toward::OWN_SIDE, Extent::Small)),
    // 撇动: a 丿 stroke, down toward the midline.
    ("撇动", BareMove::Go(Toward::Mid(Dir::DOWN), Extent::Small)),
    ("一撇", BareMove::Go(Toward::Mid(Dir::DOWN), Extent::Small)),
    ("靠近", BareMove::Go(Toward::MIDLINE, Extent::Small)),
    ("相互靠近", BareMove::Go(Toward::MIDLINE, Extent::Small)),
    ("逐渐靠近", BareMove::Go(Toward::MIDLINE, Extent::Small)),
    (
        "折而下移",
        BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Medium),
    ),
    ("下落", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Medium)),
    // 横划, 横切: a stroke across the body; 竖划, 侧切: down.
    ("横划", BareMove::Go(Toward::MIDLINE, Extent::Small)),
    ("横切", BareMove::Go(Toward::MIDLINE, Extent::Small)),
    ("平划", BareMove::Go(Toward::MIDLINE, Extent::Small)),
    ("竖划", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("竖切", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("侧切", BareMove::Go(Toward::Abs(Dir::DOWN), Extent::Small)),
    ("抹一下", BareMove::Go(Toward::OWN_SIDE, Extent::Small)),
    ("移开", BareMove::Go(Toward::OWN_SIDE, Extent::Medium)),
    ("抽出", BareMove::Away),
    ("拔出", BareMove::Away),
    ("移出", BareMove::Away),
    ("钻出", BareMove::Away),
    ("点动", BareMove::Tap),
    ("一点", BareMove::Tap),
    ("碰动", BareMove::Tap),
    ("颠动", BareMove::Shake(Dir::UP)),
    ("晃动", BareMove::Shake(Dir::LEFT)),
    ("摆动", BareMove::Shake(Dir::LEFT)),
    ("摇动", BareMove::Shake(Dir::LEFT)),
    ("扇动", BareMove::Shake(Dir::LEFT)),
    ("晃", BareMove::Shake(Dir::LEFT)),
    ("移动", BareMove::Shake(Dir::LEFT)),
    ("微移", BareMove::Shake(Dir::LEFT)),
    ("动", BareMove::Shake(Dir::LEFT)),
    ("抖动", BareMove::Wiggle),
    ("颤动", BareMove::Wiggle),
    ("振动", BareMove::Wiggle),
    ("抖", BareMove::Wiggle),
];

/// How a verb with no direction goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BareMove {
    Go(Toward, Extent),
    Away,
    Tap,
    Shake(Dir),
    Wiggle,
    /// 倒下: the hand falls over, turning down.
    Fall,
}

fn bare_verb(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    let small = c.eat_any(SMALL_WORDS);
    c.eat("用力");
    c.eat("随意");
    let Some(m) = c.eat_table(BARE_VERBS) else {
        return false;
    };
    let verb_end = c.pos;
    let stutter = c.s[..verb_end].ends_with("一顿一顿");
    // 移动, 动 with no way and no count (然后移动): not said where; left unread.
    if matches!(m, BareMove::Shake(Dir::LEFT))
        && !small
        && !c.s[..verb_end].ends_with("晃动")
        && !c.s[..verb_end].ends_with("摆动")
        && !c.s[..verb_end].ends_with("摇动")
        && !c.s[..verb_end].ends_with("扇动")
        && !c.s[..verb_end].ends_with("微移")
        && !c.s[..verb_end].ends_with('晃')
        && !c
            .rest()
            .starts_with(|ch: char| "一两二三几数多".contains(ch))
    {
        return false;
    }
    match m {
        BareMove::Go(t, e) => facts.push(Fact::Move(Motion::Straight(
            t,
            if small { Extent::Small } else { e },
        ))),
        BareMove::Away => facts.push(Fact::Move(Motion::Away(Extent::Medium))),
        BareMove::Tap => facts.push(Fact::Move(Motion::Tap)),
        BareMove::Shake(axis) => facts.push(Fact::Move(Motion::Shake(axis))),
        BareMove::Wiggle => facts.push(Fact::Wiggle),
        BareMove::Fall => facts.push(Fact::TurnToward(Toward::Abs(Dir::DOWN))),
    }
    if stutter {
        facts.push(Fact::Repeat(2));
    }
    c.eat_any(&["少许距离", "少许"]);
    push_count(c, facts);
    true
}

fn bare_count(c: &mut Cur, facts: &mut Vec<Fact>) -> bool {
    match count(c) {
        Some(n) => {
            facts.push(Fact::Repeat(n));
            true
        }
        None => false,
    }
}

/// The shapes two hands compose (搭成“…”形), by the character; anything else is an unnamed
/// composition.
fn composed(shape: &str) -> &'static str {
    match shape {
        "∧" | "人" | "入" | "八" | "个" => "roof",
        "十" | "十字" | "乂" | "×" | "X" => "cross",
        "∨" | "V" => "vee",
        "工" | "T" | "丁" | "上" | "土" | "井" | "口" | "田" | "日" | "目" | "山" | "川" | "中"
        | "干" | "士" | "王" | "古" | "共" | "开" | "+" => "cross",
        "介" | "△" => "roof",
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
    // Spaces (some entries have an ideographic one inside a word) say nothing.
    let text: String = strip_alternatives(text)
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect();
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
            facts("由上往下移到左手掌心"),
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
    fn finger_groups_act_and_pinch() {
        // The fingers as the subject of a movement: the hand's fingers flex.
        let f = facts("食、中、无名、小指一起弯动三下");
        assert!(
            matches!(
                f[0],
                Fact::Part {
                    contact: "middle",
                    ..
                }
            ),
            "{f:?}"
        );
        assert!(f.contains(&Fact::Flex("bend")), "{f:?}");
        // Fingertips on the other hand's wrist: contact there.
        let f = facts("食、中指指尖按住左手的脉门");
        assert!(f.contains(&Fact::Place {
            place: "other-wrist",
            touch: true
        }));
        // A pinch at a place: the pinch, touching there.
        let f = facts("拇、食指捏一下鼻尖");
        assert!(f.contains(&Fact::Grip("pinch")), "{f:?}");
        assert!(f.contains(&Fact::Place {
            place: "nose",
            touch: true
        }));
        let f = facts("拇、食、中指捏着左手小指");
        assert!(f.contains(&Fact::Grip("pinch3")), "{f:?}");
        // A flick: pinch, then open.
        assert!(facts("拇、食指先相捏").contains(&Fact::Grip("pinch")));
        assert_eq!(
            facts("再弹动两下"),
            [Fact::Then, Fact::Flex("open"), Fact::Repeat(2)]
        );
        // A finger against another of the same hand is the shape's detail.
        assert_eq!(facts("拇指尖按于中指根部"), [Fact::Note]);
        assert_eq!(facts("拇指张开"), [Fact::Note]);
    }

    #[test]
    fn paths_go_to_places() {
        assert_eq!(
            facts("从嘴前向前移出"),
            [
                Fact::Place {
                    place: "mouth",
                    touch: false
                },
                Fact::Move(Motion::Straight(Toward::Abs(Dir::OUT), Extent::Medium))
            ]
        );
        assert_eq!(
            facts("插入左手虎口内"),
            [Fact::EndPlace {
                place: "other-thumb",
                touch: true
            }]
        );
        assert_eq!(
            facts("按向前额"),
            [Fact::EndPlace {
                place: "forehead",
                touch: true
            }]
        );
        assert_eq!(
            facts("向后做曲线形移动"),
            [Fact::Move(Motion::Arc(
                Toward::Abs(Dir::IN),
                Extent::Medium
            ))]
        );
        assert_eq!(
            facts("立于左手掌心上"),
            [Fact::Place {
                place: "other-palm",
                touch: true
            }]
        );
        assert_eq!(
            facts("贴于下嘴唇"),
            [Fact::Place {
                place: "mouth",
                touch: true
            }]
        );
        let f = facts("在头一侧上方转动两圈");
        assert_eq!(
            f[0],
            Fact::Place {
                place: "head-top",
                touch: false
            }
        );
        assert!(matches!(f[1], Fact::Move(Motion::Circle(..))));
        // 从左手虎口内抽出: out of the base, its way not said.
        assert_eq!(
            facts("从左手掌心下抽出")[1],
            Fact::Move(Motion::Away(Extent::Medium))
        );
        // 左手旁: beside the other hand, not on it.
        assert_eq!(
            facts("放在左手旁"),
            [Fact::Place {
                place: "other-hand",
                touch: false
            }]
        );
    }

    #[test]
    fn directions_join_their_words() {
        assert_eq!(
            facts("掌心朝前斜下方"),
            [Fact::Facing(Facet::Palm, Toward::Abs(Dir(0, -1, 1)))]
        );
        assert_eq!(
            facts("指尖分别向左右斜前方"),
            [Fact::Facing(Facet::Tips, Toward::Own(Dir::OUT))]
        );
        assert_eq!(
            facts("向右斜前方移动"),
            [Fact::Move(Motion::Straight(
                Toward::Abs(Dir(-1, 0, 1)),
                Extent::Medium
            ))]
        );
        assert_eq!(
            facts("然后向两侧上方移开"),
            [
                Fact::Then,
                Fact::Move(Motion::Straight(Toward::Own(Dir::UP), Extent::Medium))
            ]
        );
        // 左手 is a place, not the direction 左.
        assert!(matches!(
            facts("指向左手拇指")[0],
            Fact::Place {
                place: "other-thumb",
                ..
            }
        ));
    }

    #[test]
    fn repeats_sizes_and_swaps() {
        assert_eq!(facts("重复一次"), [Fact::RepeatMore(1)]);
        assert_eq!(facts("互换位置"), [Fact::Swap]);
        assert_eq!(facts("幅度要大些"), [Fact::Size(Extent::Large)]);
        assert_eq!(facts("动作幅度大些"), [Fact::Size(Extent::Large)]);
        assert_eq!(
            facts("划一大圈"),
            [Fact::Move(Motion::Circle(Dir::IN, Extent::Large))]
        );
        assert_eq!(
            facts("向上一提"),
            [Fact::Move(Motion::Straight(
                Toward::Abs(Dir::UP),
                Extent::Small
            ))]
        );
        assert_eq!(
            facts("再向上一挑"),
            [
                Fact::Then,
                Fact::Move(Motion::Straight(Toward::Abs(Dir::UP), Extent::Small))
            ]
        );
        assert_eq!(facts("右手微转两下")[1..], [Fact::Turn, Fact::Repeat(2)]);
        assert_eq!(
            facts("向下转腕"),
            [Fact::TurnToward(Toward::Abs(Dir::DOWN))]
        );
        // 转动 alone circles; a wrist that turns says so.
        assert!(matches!(
            facts("在前额转动几下")[1],
            Fact::Move(Motion::Circle(..))
        ));
        assert_eq!(facts("手腕转动两下"), [Fact::Turn, Fact::Repeat(2)]);
    }

    #[test]
    fn the_hands_open_and_part() {
        assert_eq!(
            facts("然后分开并张开五指"),
            [Fact::Then, Fact::Apart, Fact::ToShape("finger2345")]
        );
        assert_eq!(facts("然后打开"), [Fact::Then, Fact::Apart]);
        assert_eq!(facts("然后向两侧打开"), [Fact::Then, Fact::Apart]);
        let f = facts("手腕交叉相搭");
        assert!(matches!(
            f[0],
            Fact::Part {
                contact: "wrist",
                ..
            }
        ));
        assert_eq!(f[1], Fact::Pair(Pair::Crossed));
        assert_eq!(
            facts("双手五指与手掌成“┐”形"),
            [Fact::Subject(Who::Both), Fact::Shape("flat-bent")]
        );
    }

    #[test]
    fn faces_heads_and_what_has_no_field() {
        assert_eq!(facts("头同时微抬"), [Fact::Head("back")]);
        assert_eq!(facts("头稍低"), [Fact::Head("forward")]);
        assert_eq!(facts("口微张"), [Fact::Mouth("open")]);
        assert_eq!(facts("眼睛睁大"), [Fact::Face("wide-eyes")]);
        assert!(matches!(facts("闭眼")[..], [Fact::Unexpressed(_)]));
        assert!(matches!(facts("身体向前倾")[..], [Fact::Unexpressed(_)]));
        assert!(matches!(facts("书空“人”字")[..], [Fact::Unexpressed(_)]));
        assert!(matches!(
            facts("面露莫名的表情")[..],
            [Fact::Unexpressed(_)]
        ));
        // A path made beside another at once (边…边…) is marked.
        assert!(facts("边上下晃动边向左移动")
            .iter()
            .any(|f| matches!(f, Fact::Unexpressed(_))));
    }

    #[test]
    fn fingers_held_are_shapes_not_details() {
        assert_eq!(
            facts("一手食指直立"),
            [
                Fact::Subject(Who::One),
                Fact::Shape("finger2"),
                Fact::Form(Form::Upright)
            ]
        );
        // 其他三指 after a ring of thumb and index: the OK hand.
        assert_eq!(facts("其他三指直立"), [Fact::OthersOut]);
        // 右手如执笔状: a likeness, but the clauses after it speak of the right hand.
        assert_eq!(
            facts("右手如握笔状"),
            [Fact::Subject(Who::Right), Fact::Note]
        );
        assert_eq!(
            facts("一手打数字“九”手势"),
            [Fact::Subject(Who::One), Fact::Shape("hook2")]
        );
    }

    #[test]
    fn pointing_is_signed_not_a_note() {
        assert_eq!(
            facts("指一下自己")[0],
            Fact::Facing(Facet::Tips, Toward::Abs(Dir::IN))
        );
        assert_eq!(
            facts("指向对方")[0],
            Fact::Facing(Facet::Tips, Toward::Abs(Dir::OUT))
        );
        // A composition of the two hands is not an explanation.
        assert!(facts("右手食指与左手拇指搭成“十”字形").contains(&Fact::Compose("cross")));
    }

    #[test]
    fn alternatives_and_uses_are_left_out() {
        assert_eq!(
            strip_alternatives("一手伸拇指（或一手斜伸），指向自己。"),
            "一手伸拇指，指向自己。"
        );
        assert_eq!(
            strip_alternatives("一手拇指直立，掌心向内；也可以一手拇指横伸，手背向内。"),
            "一手拇指直立，掌心向内；"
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
