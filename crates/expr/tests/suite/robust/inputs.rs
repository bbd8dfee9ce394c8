//! Random and hostile inputs for the parser.

// ---------------------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------------------

/// SplitMix64: small, deterministic, good enough to pick tokens.
pub struct Rng(pub u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n > 0`).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// A number in `lo..=hi`.
    fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + self.below(hi - lo + 1)
    }

    /// True with probability `percent`/100.
    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// The grammar's alphabet as tokens, for token soups.
pub const TOKENS: &[&str] = &[
    "0", "1", "2", "3", "4", "5", "6", "7", "8", "9", ".", "e", "E", "+", "-", "*", "/", "^", "(",
    ")", "[", "]", ",", "'", " ", "a", "b", "x", "y", "z", "t", "pi", "sin", "cos", "atan2", "min",
    "der",
];

/// Characters for random strings: the alphabet, the rest of printable ASCII, controls and a
/// few multi-byte characters, including Unicode spaces.
pub const CHARS: &[char] = &[
    '0',
    '1',
    '2',
    '9',
    '.',
    'e',
    'E',
    '+',
    '-',
    '*',
    '/',
    '^',
    '(',
    ')',
    '[',
    ']',
    ',',
    '\'',
    ' ',
    'a',
    'b',
    'x',
    'y',
    'z',
    't',
    'p',
    'i',
    's',
    'n',
    '_',
    '\t',
    '\n',
    '\r',
    '\0',
    '#',
    '"',
    '!',
    '?',
    '{',
    '}',
    '|',
    '&',
    '=',
    '<',
    '>',
    '~',
    '`',
    '@',
    '$',
    '%',
    ';',
    ':',
    '\\',
    '×',
    '·',
    '÷',
    '−',
    '–',
    '’',
    '′',
    'é',
    'π',
    'θ',
    '😀',
    '\u{a0}',
    '\u{2028}',
    '\u{3000}',
    '\u{feff}',
    '\u{200b}',
    '\u{7f}',
    '\u{1b}',
    'ẞ',
    '\u{10ffff}',
];

pub const FUNCS1: &[&str] = &[
    "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp", "log", "sqrt",
    "abs", "sign",
];
pub const FUNCS2: &[&str] = &["atan2", "min", "max"];
pub const NAMES: &[&str] = &[
    "x", "y", "z", "a", "b", "theta", "x1", "x_2", "k", "kx", "m", "R", "omega", "i",
];
pub const NUMBERS: &[&str] = &[
    "0", "1", "2", "3", "10", "0.5", ".5", "2.", "1e3", "1e-3", "6.02E23", "0.1", "1.5", "100",
    "4", "0.25",
];
pub const UNITS: &[&str] = &[
    "m",
    "s",
    "kg",
    "ft",
    "g",
    "m/s",
    "kg*m^2",
    "1/s",
    "m/s^2",
    "kg*(m/s)^2",
    "N",
    "lbf/ft",
];

/// A random well-formed expression of nesting at most `depth`, spending at most `der_budget`
/// time derivatives (derivatives of nested functions grow fast: see the hang test below).
pub fn expression(rng: &mut Rng, depth: usize, der_budget: &mut usize) -> String {
    if depth == 0 || rng.chance(30) {
        return atom(rng, der_budget);
    }
    let d = depth - 1;
    match rng.below(12) {
        0..=2 => {
            let n = rng.range(2, 4);
            let ops = ["+", "-", " + ", " - "];
            let mut s = expression(rng, d, der_budget);
            for _ in 1..n {
                s += *rng.pick(&ops);
                s += &expression(rng, d, der_budget);
            }
            s
        }
        3..=4 => {
            let n = rng.range(2, 4);
            let ops = ["*", "/", " * ", " / "];
            let mut s = expression(rng, d, der_budget);
            for _ in 1..n {
                s += *rng.pick(&ops);
                s += &expression(rng, d, der_budget);
            }
            s
        }
        5 => format!(
            "{}^{}",
            operand(rng, d, der_budget),
            operand(rng, d, der_budget)
        ),
        6 => format!("-{}", operand(rng, d, der_budget)),
        7 => format!("({})", expression(rng, d, der_budget)),
        8 => format!("{}({})", rng.pick(FUNCS1), expression(rng, d, der_budget)),
        9 => format!(
            "{}({}, {})",
            rng.pick(FUNCS2),
            expression(rng, d, der_budget),
            expression(rng, d, der_budget)
        ),
        10 if *der_budget > 0 => {
            *der_budget -= 1;
            if rng.chance(50) {
                format!("der({})", expression(rng, d, der_budget))
            } else {
                format!("({})'", expression(rng, d, der_budget))
            }
        }
        _ => format!(
            "{}^{}",
            operand(rng, d, der_budget),
            rng.pick(&["2", "-1", "0.5", "3", "(1/3)", "-2"])
        ),
    }
}

/// An expression that can stand as an operand of `^` without parentheses.
pub fn operand(rng: &mut Rng, depth: usize, der_budget: &mut usize) -> String {
    if depth == 0 || rng.chance(60) {
        atom(rng, der_budget)
    } else {
        format!("({})", expression(rng, depth, der_budget))
    }
}

pub fn atom(rng: &mut Rng, der_budget: &mut usize) -> String {
    match rng.below(10) {
        0..=2 => rng.pick(NUMBERS).to_string(),
        3..=5 => rng.pick(NAMES).to_string(),
        6 => ["t", "pi"][rng.below(2)].to_string(),
        7 => {
            let primes = rng.range(1, (*der_budget).clamp(1, 2));
            *der_budget = der_budget.saturating_sub(primes);
            format!("{}{}", rng.pick(NAMES), "'".repeat(primes))
        }
        8 => {
            let index = ["1", "2", "i", "i+1", "2*i - 1", "10", "-3"];
            format!("{}[{}]", rng.pick(&["x", "q", "m"]), rng.pick(&index))
        }
        _ => format!("{} [{}]", rng.pick(NUMBERS), rng.pick(UNITS)),
    }
}

/// `src` with one small random edit: a character removed, doubled or replaced, two swapped, or
/// a token inserted.
pub fn mutate(rng: &mut Rng, src: &str) -> String {
    let mut chars: Vec<char> = src.chars().collect();
    if chars.is_empty() {
        return rng.pick(TOKENS).to_string();
    }
    let at = rng.below(chars.len());
    match rng.below(5) {
        0 => {
            chars.remove(at);
        }
        1 => chars.insert(at, chars[at]),
        2 => chars[at] = *rng.pick(CHARS),
        3 => {
            let other = rng.below(chars.len());
            chars.swap(at, other);
        }
        _ => {
            let token: Vec<char> = rng.pick(TOKENS).chars().collect();
            chars.splice(at..at, token);
        }
    }
    chars.into_iter().collect()
}

/// Hand-picked hostile inputs.
pub fn hostile() -> Vec<String> {
    let fixed: &[&str] = &[
        // Empty, blank, invisible.
        "",
        " ",
        "\t\n\r ",
        "\u{a0}",
        "\u{3000}",
        "\u{feff}",
        "\u{200b}x",
        "\0",
        "x\0",
        "\0x",
        "x +\0 y",
        // Unbalanced and mismatched brackets.
        "(",
        ")",
        "[",
        "]",
        "(()",
        "())",
        "(]",
        "[)",
        "((x)",
        "(x))",
        "x[",
        "x]",
        "x[1",
        "x[1)",
        "sin(x]",
        "sin(",
        "sin)",
        "atan2(x,",
        "atan2(,y)",
        "min(,)",
        "()",
        "[]",
        "x[]",
        "x()",
        "x[[1]]",
        "x[1][2]",
        "x[1.5]",
        "x[1e300]",
        "x[0.1+0.2]",
        "x[-0]",
        "x[i]",
        "x[t]",
        "x[pi]",
        "x[x[1]]",
        "t[1]",
        "pi[2]",
        "t'",
        "pi'",
        "pi''",
        // Operators in the wrong places.
        "+",
        "-",
        "*",
        "/",
        "^",
        "'",
        ",",
        ".",
        "e",
        "E",
        "x +",
        "-2*2*",
        "2^",
        "x *",
        "* x",
        "/ x",
        "^ x",
        "x ^ ^ y",
        "2 * * x",
        "x,y",
        "x'y",
        "'x",
        "x''''''''''",
        "(x)'",
        "(x')'",
        "-x'",
        "x'^2",
        "x^'2",
        "der",
        "der(",
        "der()",
        "der(x, y)",
        "der(der(der(x)))",
        "der(der(der(der(der(der(der(der(der(x)))))))))",
        "der(1)",
        "der(t)",
        "der(pi)",
        "der(x)'",
        "sin",
        "sin x",
        "sin()",
        "sin(x, y)",
        "atan2(x)",
        "atan2(x, y, z)",
        "sinn(x)",
        "Sin(x)",
        "SIN(x)",
        "foo(x)",
        // Numbers.
        "1e999",
        "-1e999",
        "1e308",
        "1.7976931348623157e308",
        "1.7976931348623159e308",
        "1e-400",
        "5e-324",
        "0.0000000000000000000000000000001",
        "123456789012345678901234567890",
        "1e",
        "1e+",
        "1e-",
        "1.2.3",
        "1..2",
        "..5",
        "1e3e3",
        "0x10",
        "1_000",
        "1 000",
        "00012",
        "1e0000000000000000000000000001",
        "2^1024",
        "2^-1075",
        "10^308*10",
        "0/0",
        "x/0",
        "0^0",
        "0^-1",
        "(-1)^0.5",
        "(-8)^(1/3)",
        "log(0)",
        "sqrt(-1)",
        "asin(2)",
        "exp(1000)",
        "exp(-1000)",
        "1/3",
        "2/3*x",
        "0.1*x + 1e-20",
        // Unicode.
        "2 × x",
        "a · b",
        "a ÷ b",
        "a − b",
        "a – b",
        "x’",
        "x′",
        "é",
        "café",
        "θ",
        "π",
        "😀",
        "x😀",
        "\"x\"",
        "x # comment",
        "x; y",
        "x = 1",
        "\u{10ffff}",
        "x\u{a0}y",
        "x +\u{a0}",
        "x\u{2028}+ y",
        // Quantities.
        "3 [",
        "3 []",
        "3 [m",
        "3 [m/]",
        "3 [(m]",
        "3 [m)]",
        "3 [m^]",
        "3 [m^x]",
        "3 [m^1.5]",
        "3 [m^-99999999999]",
        "3 [m^99999999999999999999]",
        "3 [1]",
        "3 [1/1]",
        "3 [2]",
        "3 [m*]",
        "3 [*m]",
        "3 [m s]",
        "3 [m][s]",
        "[m]",
        "x [m]",
        "3 [m] [s]",
        "3 [m]'",
        "-3 [m]",
        "3 [m]^2",
        "1e999 [m]",
        "1e308 [km]",
        "14 [in]",
        "4200 [lbf/ft]",
        "1 [kg*(m/s)^2]",
        "3 [((((m))))]",
        "3 [m^2^2]",
        "3 [ m / s ]",
        // Reserved names and near-misses.
        "t",
        "pi",
        "_",
        "__",
        "_1",
        "x_",
        "Rule",
        "Rule(x)",
        "EOI",
        "SOI",
        "WHITESPACE",
        "expression",
    ];
    fixed.iter().map(|s| (*s).to_string()).collect()
}

/// Families of hostile inputs around the limits (nesting 200, orders 8, 1 MiB).
pub fn hostile_families() -> Vec<String> {
    let mut out = Vec::new();
    // Not much more than 1000: each unclosed bracket is one diagnostic, and rendering them all is
    // quadratic (see `many_lexical_errors_render_in_linear_size`).
    let depths = [
        1, 2, 10, 66, 100, 150, 198, 199, 200, 201, 202, 250, 1_000, 1_500,
    ];
    for &n in &depths {
        out.push(format!("{}x{}", "(".repeat(n), ")".repeat(n)));
        out.push(format!("{}x", "(".repeat(n)));
        out.push(format!("x{}", ")".repeat(n)));
        out.push(format!("{}x{}", "[".repeat(n), "]".repeat(n)));
        out.push(format!("{}1{}", "x[".repeat(n), "]".repeat(n)));
        out.push(format!("{}x{}", "sin(".repeat(n), ")".repeat(n)));
        out.push(format!("{}x{}", "der(".repeat(n), ")".repeat(n)));
        out.push(format!("{}x{}", "(-".repeat(n), ")".repeat(n)));
        out.push(format!("{}x{}", "atan2(x, ".repeat(n), ")".repeat(n)));
        out.push(vec!["x"; n + 1].join("^"));
        out.push(vec!["2"; n + 1].join("^"));
        out.push(vec!["a"; n + 1].join("^-"));
        out.push(format!("{}x", "-".repeat(n)));
        out.push(format!("{}x", "+".repeat(n)));
        out.push(format!("{}x", "-+".repeat(n / 2 + 1)));
        out.push(format!("{}x", "- ".repeat(n)));
        out.push(format!("x{}y", "-".repeat(n)));
        out.push(format!("x{}", "'".repeat(n)));
        out.push(format!("(x{})'", "'".repeat(n.min(20))));
        out.push(format!("{}{}", "x".repeat(n * 10), "'".repeat(n % 9)));
        out.push(format!("{}x{}", "(".repeat(n / 3), ")^x".repeat(n / 3)));
        out.push(format!("{}{}", "(".repeat(n / 2), "-x^".repeat(n / 2)));
        out.push(vec!["x"; n + 1].join("+"));
        out.push(vec!["x"; n + 1].join("*"));
        out.push(vec!["x"; n + 1].join("/"));
        out.push(vec!["x"; n + 1].join("-"));
    }
    // Primes around the highest derivative order.
    for n in 0..=12 {
        out.push(format!("x{}", "'".repeat(n)));
        out.push(format!("{}x{}", "der(".repeat(n), ")".repeat(n)));
        out.push(format!("(2*x){}", "'".repeat(n)));
        out.push(format!("der(2*x{})", "'".repeat(n)));
        out.push(format!("sin(x){}", "'".repeat(n.min(6))));
    }
    // Long names and long flat expressions.
    out.push("x".repeat(10_000));
    out.push("_".repeat(10_000));
    out.push(format!("{}(x)", "s".repeat(5_000)));
    out.push(format!("sin{}(x)", "n".repeat(5_000)));
    out.push(format!("1{}", "0".repeat(400)));
    out.push(format!("0.{}1", "0".repeat(400)));
    out.push(format!("1e{}", "9".repeat(400)));
    out.push(format!("x[{}]", "9".repeat(30)));
    out.push(
        (0..2_000)
            .map(|i| format!("x{i}"))
            .collect::<Vec<_>>()
            .join(" + "),
    );
    out.push(
        (0..2_000)
            .map(|i| format!("{i}*y{}", i % 7))
            .collect::<Vec<_>>()
            .join(" - "),
    );
    out.push(" ".repeat(100_000));
    out.push(format!("{}x{}", " ".repeat(50_000), " ".repeat(50_000)));
    out.push("\n".repeat(1_000) + "x +");
    out.push("x".repeat(sulky_expr::parse::MAX_LEN + 1));
    out.push(format!("{}+", "1+".repeat(10_000)));
    out
}

/// Every input of the sweep: hostile ones, token soups, random characters, random well-formed
/// expressions and mutations of them.
pub fn all_inputs() -> Vec<String> {
    let mut rng = Rng(0x5eed_f00d_c0ff_ee01);
    let mut out = hostile();
    out.extend(hostile_families());
    // Token soups over the grammar's alphabet.
    for _ in 0..3_000 {
        let n = rng.range(1, 40);
        let s: String = (0..n).map(|_| *rng.pick(TOKENS)).collect();
        out.push(s);
    }
    // Random characters.
    for _ in 0..1_500 {
        let n = rng.range(0, 30);
        let s: String = (0..n).map(|_| *rng.pick(CHARS)).collect();
        out.push(s);
    }
    // Well-formed expressions, and each with a few mutations.
    for _ in 0..2_500 {
        let depth = rng.range(1, 4);
        let mut budget = rng.range(0, 2);
        let e = expression(&mut rng, depth, &mut budget);
        let m1 = mutate(&mut rng, &e);
        let m2 = mutate(&mut rng, &m1);
        out.push(e);
        out.push(m1);
        out.push(m2);
    }
    out
}
