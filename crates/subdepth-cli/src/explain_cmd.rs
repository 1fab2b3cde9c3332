//! `subdepth explain`: the derivation of `D_k0`, γ and the depth, step by step (the core's
//! `explain` module), rendered as text, a LaTeX handout or JSON.

use std::fmt::Write as _;

use clap::{Args, ValueEnum};
use subdepth_core::Mode;
use subdepth_core::exact::Exact;
use subdepth_core::explain::{DEFAULT_BETA, DEFAULT_EPS, ExplainRequest, Explanation};

use crate::args::{ModeArg, SchemeArgs};
use crate::output::print_json;

/// How `explain` writes the derivation.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum ExplainFormat {
    /// Plain text (default).
    #[default]
    Text,
    /// A complete LaTeX document (amsmath, booktabs, longtable) for pdflatex.
    Latex,
    /// One JSON object.
    Json,
}

/// Arguments of `explain`.
#[derive(Args, Debug)]
pub(crate) struct ExplainArgs {
    #[command(flatten)]
    pub(crate) scheme: SchemeArgs,
    /// The number of convolutions k0 (1..4).
    #[arg(long = "k0", value_name = "K", default_value_t = 2)]
    pub(crate) k0: usize,
    /// sound (default) or paper.
    #[arg(long, value_enum, default_value_t = ModeArg::Sound)]
    pub(crate) mode: ModeArg,
    /// β, the largest difference of consecutive control points (exact expression).
    #[arg(long, default_value = DEFAULT_BETA, allow_hyphen_values = true)]
    pub(crate) beta: String,
    /// The tolerance ε (exact expression, > 0).
    #[arg(long, default_value = DEFAULT_EPS, allow_hyphen_values = true)]
    pub(crate) eps: String,
    /// text (default), latex or json.
    #[arg(long, value_enum, default_value_t = ExplainFormat::Text)]
    pub(crate) format: ExplainFormat,
}

pub(crate) fn run(a: &ExplainArgs) -> Result<(), String> {
    let req = ExplainRequest {
        scheme: a.scheme.spec()?,
        k0: Some(a.k0),
        mode: Some(a.mode.into()),
        beta: Some(a.beta.clone()),
        eps: Some(a.eps.clone()),
    };
    let e = req.run().map_err(|e| e.to_string())?;
    match a.format {
        ExplainFormat::Json => print_json(&e)?,
        ExplainFormat::Text => print!("{}", text(&e)),
        ExplainFormat::Latex => print!("{}", latex(&e)),
    }
    Ok(())
}

fn list(v: &[Exact]) -> String {
    v.iter()
        .map(Exact::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// An exact fraction longer than this is shown by its value (the JSON has every digit).
const LONG: usize = 40;

fn approx(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) {
        format!("{v:.6e}")
    } else {
        format!("{v:.6}")
    }
}

/// `p/q ≈ 0.xxxxx`, or `p` for integers; a long fraction by its digit counts.
fn num(x: &Exact) -> String {
    let s = x.to_string();
    if x.0.is_integer() && s.len() <= LONG {
        s
    } else if s.len() > LONG {
        format!(
            "{} (rounded; the exact fraction of {} / {} digits is in --format json)",
            approx(x.value()),
            x.0.numer().to_string().trim_start_matches('-').len(),
            x.0.denom().to_string().len()
        )
    } else {
        format!("{s} ≈ {}", approx(x.value()))
    }
}

fn scheme_name(e: &Explanation) -> String {
    let mut s = e
        .scheme
        .name
        .clone()
        .unwrap_or_else(|| "hand-typed scheme".into());
    for (k, v) in &e.scheme.params {
        let _ = write!(s, ", {k} = {v}");
    }
    s
}

/// The derivation as plain text.
pub(crate) fn text(e: &Explanation) -> String {
    let mut o = String::new();
    let k0 = e.k0;
    let m = 1u64 << k0;
    let _ = writeln!(
        o,
        "Derivation of D_{k0} for {} [{} mode]\n",
        scheme_name(e),
        e.mode
    );
    let _ = writeln!(o, "1. The rules (eq. 1), each summing to 1 (eq. 2):");
    let _ = writeln!(o, "   a0 = ({})", list(&e.a0));
    let _ = writeln!(o, "   a1 = ({})\n", list(&e.a1));
    let d = &e.difference;
    let _ = writeln!(
        o,
        "2. Difference rules (eq. 3): b0_m = sum_(l<=m) (a0_l - a1_l), b1_m = a0_m - b0_m"
    );
    let _ = writeln!(o, "   b0 = ({})", list(&d.b0));
    let _ = writeln!(o, "   b1 = ({})", list(&d.b1));
    match e.mode {
        Mode::Paper => {
            let _ = writeln!(
                o,
                "   Interleaved as in eq. (4), d = (b0_0, b1_0, b0_1, b1_1, ...) (what Table 1 used):"
            );
        }
        Mode::Sound => {
            let _ = writeln!(
                o,
                "   Interleaved as in eq. (7), each rule reversed, d = (b0_t, b1_t, b0_(t-1), ...):\n   the mask of the true difference operator Df^(k+1)_(2i+e) = sum_m b_(e,m) Df^k_(i+m):"
            );
        }
    }
    let _ = writeln!(o, "   d = ({})\n", list(&d.mask));
    let _ = writeln!(
        o,
        "3. The k-fold masks (eq. 10): C^[k](z) = C^[k-1](z) * d(z^(2^(k-1))), C^[0] = 1"
    );
    for l in &e.convolution {
        let _ = writeln!(
            o,
            "   C^[{}] = C^[{}](z) d(z^{}): {} coefficients",
            l.level,
            l.level - 1,
            l.stride,
            l.mask.len()
        );
        let _ = writeln!(o, "     ({})", list(&l.mask));
    }
    let _ = writeln!(
        o,
        "\n4. Residue classes r mod 2^{k0} = {m} of C^[{k0}] (eqs. 13-14): sum_n |C^[{k0}]_(r + {m} n)|"
    );
    for c in &e.classes {
        let mark = if c.attains { "  <== max" } else { "" };
        let _ = writeln!(
            o,
            "   r = {:>2}: |{}| = {}{mark}",
            c.residue,
            c.coefficients
                .iter()
                .map(Exact::to_string)
                .collect::<Vec<_>>()
                .join("| + |"),
            num(&c.sum)
        );
    }
    let _ = writeln!(
        o,
        "   Eq. (15): D_{k0} = max_r = {} (attained by r = {})\n",
        num(&e.d_k0),
        e.attaining
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    );
    let g = &e.gamma;
    let _ = writeln!(
        o,
        "5. Theorem 1: a~0_j = sum_(i>j) a0_i, a~1_0 = sum_(i>=1) a1_i - 1/2, a~1_j = sum_(i>j) a1_i"
    );
    let _ = writeln!(
        o,
        "   a~0 = ({}), a~1 = ({})",
        list(&g.a_tilde0),
        list(&g.a_tilde1)
    );
    let _ = writeln!(
        o,
        "   gamma = max(sum|a~0|, sum|a~1|) = max({}, {}) = {}\n",
        g.sums[0], g.sums[1], g.gamma
    );
    let dp = &e.depth;
    let _ = writeln!(
        o,
        "6. Depth for beta = {}, eps = {} (k counts {}):",
        dp.beta,
        num(&dp.eps),
        dp.k_counts
    );
    let _ = writeln!(
        o,
        "   gamma*beta = {} * {} = {}",
        g.gamma,
        dp.beta,
        num(&dp.prefactor)
    );
    if let Some(p) = &dp.paper {
        let _ = writeln!(
            o,
            "   Theorem 2 (paper): ||F^inf - F^k|| <= gamma*beta * D^k / (1 - D) with D = D_{k0} = {}",
            e.d_k0
        );
        let _ = writeln!(
            o,
            "   Theorem 3 (paper): k = log_(1/D) (gamma*beta / (eps (1 - D))) = log_({:.6}) {} = {:.4}",
            1.0 / e.d_k0.value(),
            num(&p.x),
            p.log
        );
        let _ = writeln!(
            o,
            "   rounded to nearest (as the tables): k = {} blocks of {k0} steps = {} refinement steps",
            p.k_nearest, p.steps
        );
        let _ = writeln!(
            o,
            "   (the theorem's k >= asks for the ceiling: k = {} blocks)",
            p.k_ceiling
        );
        let _ = writeln!(
            o,
            "   Theorem 2 at k = {}: {} * ({})^{} / (1 - {}) = {}",
            p.k_nearest,
            dp.prefactor,
            e.d_k0,
            p.k_nearest,
            e.d_k0,
            num(&p.bound)
        );
    }
    if let Some(s) = &dp.sound {
        let _ = writeln!(
            o,
            "   Sound bound: ||F^inf - F^n|| <= gamma*beta * sum_(j>=n) s_j with s_j >= ||S^j||, built from"
        );
        let _ = writeln!(
            o,
            "   the exact norms D_1..D_{k0} = ({}) by submultiplicativity",
            list(&s.norms)
        );
        if let Some(b) = &s.baseline_tail {
            let _ = writeln!(
                o,
                "   baseline tail sum_(j>=n) D_{k0}^floor(j/{k0}) D_(j mod {k0}) at n = {}: {}",
                s.steps,
                num(b)
            );
        }
        if let Some(b) = &s.sharp_tail {
            let _ = writeln!(o, "   sharper tail at n = {}: {}", s.steps, num(b));
        }
        let _ = writeln!(
            o,
            "   depth n = {} refinement steps: bound {} <= eps",
            s.steps,
            num(&s.bound)
        );
        if let Some(b) = &s.bound_before {
            let _ = writeln!(o, "   (at n = {}: bound {} > eps)", s.steps - 1, num(b));
        }
    }
    if let Some(why) = &dp.no_depth {
        let _ = writeln!(o, "   {why}");
    }
    if let Some(x) = &e.discrepancy {
        let _ = writeln!(
            o,
            "\n7. Why the paper's D_{k0} differs: eq. (4) interleaves b0, b1 forwards, eq. (7) reversed."
        );
        let _ = writeln!(
            o,
            "   eq. (4) mask ({}) gives D_{k0} = {}",
            list(&x.paper_mask),
            num(&x.paper)
        );
        let _ = writeln!(
            o,
            "   eq. (7) mask ({}) gives D_{k0} = {}",
            list(&x.sound_mask),
            num(&x.sound)
        );
        let _ = writeln!(
            o,
            "   The closed polygon (in R^1) f^0 = ({}) has ||Df^0|| = {};",
            list(&x.polygon),
            x.diff0
        );
        let _ = writeln!(
            o,
            "   refined {k0} times exactly with rule (1): ||Df^{k0}|| = {}, ratio {}.",
            x.diff_k0,
            num(&x.measured)
        );
        if x.paper_exceeded {
            let _ = writeln!(
                o,
                "   So the paper's D_{k0} = {} is exceeded by a real polygon: it is not an upper bound.",
                x.paper
            );
        } else {
            let _ = writeln!(
                o,
                "   The paper's D_{k0} = {} is above this attained norm: an upper bound here, but not the norm of the true operator.",
                x.paper
            );
        }
    }
    o
}

/// An exact rational as LaTeX (`\tfrac{p}{q}`).
fn tex(x: &Exact) -> String {
    let v = &x.0;
    if v.is_integer() {
        return v.to_string();
    }
    let (n, d) = (v.numer(), v.denom());
    if num_traits::Signed::is_negative(n) {
        format!("-\\tfrac{{{}}}{{{}}}", -n, d)
    } else {
        format!("\\tfrac{{{n}}}{{{d}}}")
    }
}

fn tex_f(x: &Exact) -> String {
    let v = x.value();
    let sci = |v: f64| {
        if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) {
            let s = format!("{v:.4e}");
            let (m, e) = s
                .split_once('e')
                .map_or((s.clone(), "0".to_string()), |(m, e)| {
                    (m.to_string(), e.to_string())
                });
            format!("{m}\\cdot 10^{{{e}}}")
        } else {
            format!("{v:.6}")
        }
    };
    if x.to_string().len() > LONG {
        format!("\\approx {}", sci(v))
    } else if x.0.is_integer() {
        tex(x)
    } else {
        format!("{} \\approx {}", tex(x), sci(v))
    }
}

/// A list of coefficients as separate inline formulas, so TeX can break lines between them.
fn tex_list(v: &[Exact]) -> String {
    v.iter()
        .map(|x| format!("${}$", tex(x)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn tex_escape(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '_' | '&' | '%' | '$' | '#' | '{' | '}' => format!("\\{c}"),
            '\\' => "\\textbackslash{}".into(),
            '^' => "\\^{}".into(),
            '~' => "\\~{}".into(),
            c if c.is_ascii() => c.to_string(),
            _ => "?".into(),
        })
        .collect()
}

/// The derivation as a complete LaTeX document (pdflatex, amsmath, booktabs, longtable).
pub(crate) fn latex(e: &Explanation) -> String {
    let mut o = String::new();
    let k0 = e.k0;
    let m = 1u64 << k0;
    o.push_str(
        "\\documentclass[11pt]{article}\n\\usepackage[a4paper,margin=2.2cm]{geometry}\n\
\\usepackage{amsmath,amssymb}\n\\usepackage{booktabs}\n\\usepackage{longtable}\n\\usepackage{array}\n\
\\sloppy\\setlength{\\parindent}{0pt}\\setlength{\\parskip}{0.6ex}\n\\begin{document}\n",
    );
    let _ = writeln!(
        o,
        "\\section*{{The subdivision constant $D_{{{k0}}}$ of {}, step by step ({} mode)}}",
        tex_escape(&scheme_name(e)),
        e.mode
    );
    let _ = writeln!(
        o,
        "Following Shahzad et al., \\emph{{A Novel Numerical Algorithm to Estimate the Subdivision Depth of Binary Subdivision Schemes}}, Symmetry 2020, 12, 66. {}\n",
        match e.mode {
            Mode::Paper => {
                "\\textbf{Paper mode}: the conventions as published (eq.~(4)), which reproduce Table~1. Long fractions are shown rounded (\\texttt{subdepth explain --format json} has every digit)."
            }
            Mode::Sound => {
                "\\textbf{Sound mode}: the true difference operator (eq.~(7)), whose constants are valid bounds. Long fractions are shown rounded (\\texttt{subdepth explain --format json} has every digit)."
            }
        }
    );
    o.push_str("\\subsection*{1. The rules (eqs. 1--2)}\n");
    let _ = writeln!(
        o,
        "$f^{{k+1}}_{{2i+e}} = \\sum_{{m=0}}^{{t}} a_{{e,m}} f^k_{{i+m}}$ with\n\\[ a_0 = ({}),\\qquad a_1 = ({}), \\]\neach summing to $1$ (eq.~(2)).",
        e.a0.iter().map(tex).collect::<Vec<_>>().join(",\\ "),
        e.a1.iter().map(tex).collect::<Vec<_>>().join(",\\ ")
    );
    let d = &e.difference;
    o.push_str("\\subsection*{2. The difference rules (eq. 3) and the mask $d$}\n");
    let _ = writeln!(
        o,
        "$b_{{0,m}} = \\sum_{{l=0}}^{{m}} (a_{{0,l}} - a_{{1,l}})$, $b_{{1,m}} = a_{{0,m}} - b_{{0,m}}$:\n\\[ b_0 = ({}),\\qquad b_1 = ({}). \\]",
        d.b0.iter().map(tex).collect::<Vec<_>>().join(",\\ "),
        d.b1.iter().map(tex).collect::<Vec<_>>().join(",\\ ")
    );
    match e.mode {
        Mode::Paper => o.push_str(
            "Interleaved as in eq.~(4), $d = (b_{0,0}, b_{1,0}, b_{0,1}, b_{1,1}, \\dots)$:\n",
        ),
        Mode::Sound => o.push_str(
            "Interleaved as in eq.~(7), each rule reversed, $d = (b_{0,t}, b_{1,t}, b_{0,t-1}, \\dots)$: the mask of the true difference operator $\\Delta f^{k+1}_{2i+e} = \\sum_m b_{e,m} \\Delta f^k_{i+m}$:\n",
        ),
    }
    let _ = writeln!(o, "\n$d = ($ {} $)$.\n", tex_list(&d.mask));
    o.push_str("\\subsection*{3. The $k$-fold masks (eq. 10)}\n");
    o.push_str("$C^{[0]} = 1$ and $C^{[k]}(z) = C^{[k-1]}(z)\\, d\\bigl(z^{2^{k-1}}\\bigr)$:\n\n");
    for l in &e.convolution {
        let _ = writeln!(
            o,
            "$C^{{[{}]}}(z) = C^{{[{}]}}(z)\\, d(z^{{{}}})$, coefficients $C^{{[{}]}}_0, C^{{[{}]}}_1, \\dots$ ({} of them): {}.\n",
            l.level,
            l.level - 1,
            l.stride,
            l.level,
            l.level,
            l.mask.len(),
            tex_list(&l.mask)
        );
    }
    let _ = writeln!(
        o,
        "\\subsection*{{4. Residue classes modulo $2^{{{k0}}} = {m}$ (eqs. 13--15)}}\nFor each $r$, the sum $\\sum_n \\bigl|C^{{[{k0}]}}_{{r + {m} n}}\\bigr|$; the largest is $D_{{{k0}}}$ (eq.~(15)), marked $\\star$.\n"
    );
    o.push_str(
        "\\begin{longtable}{@{}r>{\\raggedright\\arraybackslash}p{0.62\\textwidth}l@{}}\n\\toprule\n$r$ & coefficients $C_{r + 2^{k_0} n}$ & sum \\\\\n\\midrule\n\\endhead\n",
    );
    for c in &e.classes {
        let _ = writeln!(
            o,
            "{}{} & {} & ${}$ \\\\",
            c.residue,
            if c.attains { "\\,$\\star$" } else { "" },
            tex_list(&c.coefficients),
            if c.attains {
                format!("\\mathbf{{{}}}", tex(&c.sum))
            } else {
                tex(&c.sum)
            }
        );
    }
    o.push_str("\\bottomrule\n\\end{longtable}\n");
    let _ = writeln!(
        o,
        "\\[ D_{{{k0}}} = \\max_r \\sum_n \\bigl|C^{{[{k0}]}}_{{r+{m}n}}\\bigr| = {} \\quad (r = {}). \\]",
        tex_f(&e.d_k0),
        e.attaining
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    );
    let g = &e.gamma;
    o.push_str("\\subsection*{5. Theorem 1: $\\gamma$}\n");
    let _ = writeln!(
        o,
        "$\\tilde a_{{0,j}} = \\sum_{{i>j}} a_{{0,i}}$, $\\tilde a_{{1,0}} = \\sum_{{i\\ge1}} a_{{1,i}} - \\tfrac12$, $\\tilde a_{{1,j}} = \\sum_{{i>j}} a_{{1,i}}$:\n\\[ \\tilde a_0 = ({}),\\quad \\tilde a_1 = ({}),\\qquad \\gamma = \\max\\Bigl(\\sum_j|\\tilde a_{{0,j}}|, \\sum_j|\\tilde a_{{1,j}}|\\Bigr) = \\max({}, {}) = {}. \\]",
        g.a_tilde0.iter().map(tex).collect::<Vec<_>>().join(",\\ "),
        g.a_tilde1.iter().map(tex).collect::<Vec<_>>().join(",\\ "),
        tex(&g.sums[0]),
        tex(&g.sums[1]),
        tex(&g.gamma)
    );
    let dp = &e.depth;
    let _ = writeln!(
        o,
        "\\subsection*{{6. Error bound and depth for $\\beta = {}$, $\\varepsilon = {}$}}\n$\\gamma\\beta = {} \\cdot {} = {}$.\n",
        tex(&dp.beta),
        tex_f(&dp.eps),
        tex(&g.gamma),
        tex(&dp.beta),
        tex(&dp.prefactor)
    );
    let dk = tex(&e.d_k0);
    if let Some(p) = &dp.paper {
        let _ = writeln!(
            o,
            "Theorem~2: $\\|F^\\infty - F^k\\|_\\infty \\le \\gamma\\beta\\, \\dfrac{{D_{{{k0}}}^k}}{{1 - D_{{{k0}}}}}$. Theorem~3:\n\\[ k = \\log_{{1/D_{{{k0}}}}} \\frac{{\\gamma\\beta}}{{\\varepsilon (1 - D_{{{k0}}})}} = \\log_{{{:.6}}} \\Bigl({}\\Bigr) = {:.4}, \\]\nrounded to the nearest integer (as the tables are): $k = {}$ blocks of $k_0 = {k0}$ steps, i.e.\\ ${}$ refinement steps (the theorem's $k \\ge$ asks for the ceiling, ${}$ blocks). Substituted into Theorem~2:\n\\[ {} \\cdot \\frac{{({dk})^{{{}}}}}{{1 - {dk}}} = {}. \\]",
            1.0 / e.d_k0.value(),
            tex_f(&p.x),
            p.log,
            p.k_nearest,
            p.steps,
            p.k_ceiling,
            tex(&dp.prefactor),
            p.k_nearest,
            tex_f(&p.bound)
        );
    }
    if let Some(s) = &dp.sound {
        let _ = writeln!(
            o,
            "The sound bound: $\\|F^\\infty - F^n\\|_\\infty \\le \\gamma\\beta \\sum_{{j\\ge n}} s_j$ with $s_j \\ge \\|S^j\\|_\\infty$ built from the exact norms $D_1, \\dots, D_{{{k0}}} = $ {} by submultiplicativity; $n$ counts refinement steps.\n",
            tex_list(&s.norms)
        );
        if let Some(b) = &s.baseline_tail {
            let _ = writeln!(
                o,
                "Baseline tail at $n = {}$: $\\sum_{{j \\ge n}} D_{{{k0}}}^{{\\lfloor j/{k0} \\rfloor}} D_{{j \\bmod {k0}}} = {}$.\n",
                s.steps,
                tex_f(b)
            );
        }
        if let Some(b) = &s.sharp_tail {
            let _ = writeln!(
                o,
                "Sharper tail ($s_j = \\min_i D_i s_{{j-i}}$) at $n = {}$: ${}$.\n",
                s.steps,
                tex_f(b)
            );
        }
        let _ = writeln!(
            o,
            "Depth: $n = {}$ refinement steps, where the bound is ${} \\le \\varepsilon$",
            s.steps,
            tex_f(&s.bound)
        );
        match &s.bound_before {
            Some(b) => {
                let _ = writeln!(
                    o,
                    "(at $n = {}$ it is ${} > \\varepsilon$).\n",
                    s.steps - 1,
                    tex_f(b)
                );
            }
            None => o.push_str(".\n\n"),
        }
    }
    if let Some(why) = &dp.no_depth {
        let _ = writeln!(
            o,
            "\\textbf{{No depth}}: {}.\n",
            tex_escape(
                &why.replace('≥', ">=")
                    .replace('‖', "||")
                    .replace('∞', "inf")
                    .replace('−', "-")
            )
        );
    }
    if let Some(x) = &e.discrepancy {
        let _ = writeln!(
            o,
            "\\subsection*{{7. Why the paper's $D_{{{k0}}}$ differs}}\nEq.~(4) interleaves $b_0$, $b_1$ forwards, eq.~(7) reversed; only the latter is the operator that maps $\\Delta f^k$ to $\\Delta f^{{k+1}}$.\n\\begin{{center}}\\begin{{tabular}}{{@{{}}lll@{{}}}}\\toprule\nmask & $d$ & $D_{{{k0}}}$ \\\\\\midrule\neq.~(4), paper & {} & ${}$ \\\\\neq.~(7), sound & {} & ${}$ \\\\\\bottomrule\\end{{tabular}}\\end{{center}}",
            tex_list(&x.paper_mask),
            tex_f(&x.paper),
            tex_list(&x.sound_mask),
            tex_f(&x.sound)
        );
        let _ = writeln!(
            o,
            "The closed polygon in $\\mathbb R$ with points {} has $\\|\\Delta f^0\\|_\\infty = {}$; refined ${k0}$ times exactly by rule~(1) it has $\\|\\Delta f^{{{k0}}}\\|_\\infty = {}$: the ratio is ${}$.{}\n",
            tex_list(&x.polygon),
            tex(&x.diff0),
            tex(&x.diff_k0),
            tex_f(&x.measured),
            if x.paper_exceeded {
                format!(
                    " So the paper's $D_{{{k0}}} = {}$ is exceeded by a real polygon: it is not an upper bound.",
                    tex(&x.paper)
                )
            } else {
                format!(
                    " The paper's $D_{{{k0}}} = {}$ is above this attained norm: an upper bound here, but not the norm of the true operator.",
                    tex(&x.paper)
                )
            }
        );
    }
    o.push_str("\\end{document}\n");
    o
}
