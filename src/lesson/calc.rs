//! The arithmetic a page works out in its text ("γ²⁰ ≈ 0.12", "25 · 5 · 4 = 500",
//! "(1 − γᵀ)/(1 − γ) is 95 at γ = 0.99"), evaluated for the `calc(EXPR)` claim measure so
//! that a slip in a worked example fails `lessons verify` like any other claim.
//!
//! EXPR has numbers, `+ - * / ^` (`^` binds tightest and groups to the right, as on
//! paper), parentheses, the functions `sqrt ln log10 exp abs min max`, and what the
//! caller's [`Scope`] knows: the page's settings by name (`gamma`, `epsilon_decay`,
//! `env.noise`) and table look-ups such as `prob(8,3,4)` — so a claim with `across`
//! evaluates the formula at each end of the range, and can compare the environment with
//! the page's formula ("the intended way with probability 1 − noise"). `·`, `×` and `−`
//! are accepted for `*`, `*` and `-`, so an expression can be copied from the page.

/// What an expression's names and non-mathematical functions mean.
pub trait Scope {
    /// The value of a setting.
    fn value(&self, name: &str) -> Option<f64>;
    /// A function of the caller's (`None`: there is none of that name).
    fn call(&self, _function: &str, _args: &[f64]) -> Option<Result<f64, String>> {
        None
    }
}

/// Settings only, from a closure.
impl<F: Fn(&str) -> Option<f64>> Scope for F {
    fn value(&self, name: &str) -> Option<f64> {
        self(name)
    }
}

/// Evaluates `expr` in `scope`.
pub fn eval(expr: &str, scope: &dyn Scope) -> Result<f64, String> {
    let tokens = tokens(expr)?;
    let mut parser = Parser {
        tokens: &tokens,
        at: 0,
        scope,
    };
    let value = parser.sum()?;
    match parser.tokens.get(parser.at) {
        None => Ok(value),
        Some(t) => Err(format!("unexpected `{}` in `{expr}`", t.text())),
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Op(char),
    Open,
    Close,
    Comma,
}

impl Token {
    fn text(&self) -> String {
        match self {
            Token::Number(x) => x.to_string(),
            Token::Name(n) => n.clone(),
            Token::Op(c) => c.to_string(),
            Token::Open => "(".into(),
            Token::Close => ")".into(),
            Token::Comma => ",".into(),
        }
    }
}

fn tokens(expr: &str) -> Result<Vec<Token>, String> {
    let chars: Vec<char> = expr.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        i += 1;
        match c {
            ' ' | '\t' => {}
            '+' | '-' | '*' | '/' | '^' => out.push(Token::Op(c)),
            '·' | '×' => out.push(Token::Op('*')),
            '−' => out.push(Token::Op('-')),
            '(' => out.push(Token::Open),
            ')' => out.push(Token::Close),
            ',' => out.push(Token::Comma),
            _ if c.is_ascii_digit() || c == '.' => {
                while i < chars.len()
                    && (chars[i].is_ascii_digit()
                        || chars[i] == '.'
                        || matches!(chars[i], 'e' | 'E')
                            && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit() || *d == '-'))
                {
                    i += if matches!(chars[i], 'e' | 'E') && chars[i + 1] == '-' {
                        2
                    } else {
                        1
                    };
                }
                let text: String = chars[start..i].iter().collect();
                let x = text
                    .parse()
                    .map_err(|_| format!("`{text}` is not a number in `{expr}`"))?;
                out.push(Token::Number(x));
            }
            _ if c.is_ascii_alphabetic() || c == '_' => {
                while i < chars.len() && (chars[i].is_ascii_alphanumeric() || matches!(chars[i], '_' | '.')) {
                    i += 1;
                }
                out.push(Token::Name(chars[start..i].iter().collect()));
            }
            _ => return Err(format!("`{c}` cannot appear in `{expr}`")),
        }
    }
    Ok(out)
}

struct Parser<'a> {
    tokens: &'a [Token],
    at: usize,
    scope: &'a dyn Scope,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at)
    }

    fn eat(&mut self, token: &Token) -> bool {
        let hit = self.peek() == Some(token);
        self.at += usize::from(hit);
        hit
    }

    fn sum(&mut self) -> Result<f64, String> {
        let mut x = self.product()?;
        loop {
            if self.eat(&Token::Op('+')) {
                x += self.product()?;
            } else if self.eat(&Token::Op('-')) {
                x -= self.product()?;
            } else {
                return Ok(x);
            }
        }
    }

    fn product(&mut self) -> Result<f64, String> {
        let mut x = self.unary()?;
        loop {
            if self.eat(&Token::Op('*')) {
                x *= self.unary()?;
            } else if self.eat(&Token::Op('/')) {
                x /= self.unary()?;
            } else {
                return Ok(x);
            }
        }
    }

    fn unary(&mut self) -> Result<f64, String> {
        if self.eat(&Token::Op('-')) {
            return Ok(-self.unary()?);
        }
        let base = self.atom()?;
        // −2^2 is −4 and 2^3^2 is 2^9, as on paper.
        if self.eat(&Token::Op('^')) {
            return Ok(base.powf(self.unary()?));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<f64, String> {
        let token = self.peek().cloned().ok_or("the expression ends too early")?;
        self.at += 1;
        match token {
            Token::Number(x) => Ok(x),
            Token::Open => {
                let x = self.sum()?;
                if !self.eat(&Token::Close) {
                    return Err("a `(` is not closed".into());
                }
                Ok(x)
            }
            Token::Name(n) if self.eat(&Token::Open) => {
                let mut args = vec![self.sum()?];
                while self.eat(&Token::Comma) {
                    args.push(self.sum()?);
                }
                if !self.eat(&Token::Close) {
                    return Err(format!("`{n}(` is not closed"));
                }
                match self.scope.call(&n, &args) {
                    Some(result) => result,
                    None => call(&n, &args),
                }
            }
            Token::Name(n) => self
                .scope
                .value(&n)
                .ok_or_else(|| format!("`{n}` is not a numeric setting of this page")),
            other => Err(format!("unexpected `{}`", other.text())),
        }
    }
}

fn call(function: &str, args: &[f64]) -> Result<f64, String> {
    let one = |f: fn(f64) -> f64| match args {
        [x] => Ok(f(*x)),
        _ => Err(format!("`{function}` takes one argument, got {}", args.len())),
    };
    match function {
        "sqrt" => one(f64::sqrt),
        "ln" => one(f64::ln),
        "log10" => one(f64::log10),
        "exp" => one(f64::exp),
        "abs" => one(f64::abs),
        "min" => Ok(args.iter().copied().fold(f64::INFINITY, f64::min)),
        "max" => Ok(args.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
        _ => Err(format!(
            "unknown function `{function}`; the functions are sqrt, ln, log10, exp, abs, min, max"
        )),
    }
}
