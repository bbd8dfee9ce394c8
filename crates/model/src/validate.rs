//! YAML tree → [`Model`]: the top level of the document, names declared across sections, then
//! each section in dependency order (parameters, coordinates, inputs, the formulation).

use std::collections::HashMap;

use sulky_expr::{Diagnostic, Span};

use crate::ctx::{Ctx, Fields, list};
use crate::model::{Component, ComponentKind, Model, Source, UnitSystem};
use crate::names::{Sym, Symbols, is_identifier, is_reserved};
use crate::raw::Yaml;

/// The top-level keys.
pub(crate) const TOP: [&str; 13] = [
    "sulky",
    "name",
    "description",
    "units",
    "parameters",
    "coordinates",
    "inputs",
    "bodies",
    "components",
    "lagrangian",
    "equations",
    "matrices",
    "simulate",
];

/// Validates the document; returns the model (when it could be built) and every diagnostic.
pub(crate) fn validate(
    source: &Source,
    root: &Yaml,
    overrides: &[(String, String)],
) -> (Option<Model>, Vec<Diagnostic>) {
    let mut cx = Ctx {
        src: &source.text,
        diags: Vec::new(),
        units: UnitSystem::Si,
        read: Default::default(),
        base: crate::tables::base_folder(&source.path),
    };
    let model = build(&mut cx, source, root, overrides);
    (model, cx.diags)
}

fn build(
    cx: &mut Ctx,
    source: &Source,
    root: &Yaml,
    overrides: &[(String, String)],
) -> Option<Model> {
    let top = cx.fields(root, "", &TOP, &["sulky"])?;
    version(cx, &top);
    cx.units = units(cx, &top);
    let text_of = |cx: &mut Ctx, key: &str| {
        top.get(key).and_then(|n| {
            cx.text(n, key, "a text")
                .map(|_| n.value.trim().to_string())
        })
    };
    let name = text_of(cx, "name").unwrap_or_else(|| stem(&source.path));
    let description = text_of(cx, "description").unwrap_or_default();

    // Every name, across sections, declared once.
    let mut syms = Symbols::default();
    let mut taken: HashMap<String, Span> = HashMap::new();
    let mut section = |cx: &mut Ctx,
                       key: &str,
                       sym: Sym,
                       syms: &mut Symbols|
     -> (Option<Fields<'_>>, Vec<String>) {
        let Some(node) = top.get(key) else {
            return (None, Vec::new());
        };
        let Some(fields) = cx.entries(node, key) else {
            return (None, Vec::new());
        };
        let mut ok = Vec::new();
        for (name, k, _) in &fields.entries {
            let path = format!("{key}.{name}");
            if !is_identifier(name) {
                cx.error(
                    k.span,
                    &path,
                    format!("`{name}` is not a valid name"),
                    "names start with a letter and use letters, digits and `_`",
                );
            } else if is_reserved(name) {
                cx.error(k.span, &path, format!("`{name}` is reserved and cannot be declared"), "`t`, `pi`, `der`, `stretch` and the function names (sin, cos, ...) mean something already; choose another name");
            } else if let Some(first) = taken.get(name) {
                let (line, _) = sulky_expr::diag::line_col(cx.src, first.start);
                cx.error(
                    k.span,
                    &path,
                    format!("the name `{name}` is already declared (line {line})"),
                    "every parameter, coordinate, input and component needs its own name",
                );
            } else {
                taken.insert(name.clone(), k.span);
                syms.declare(name, sym);
                ok.push(name.clone());
            }
        }
        (Some(fields), ok)
    };
    let (pf, pnames) = section(cx, "parameters", Sym::Param, &mut syms);
    let (cf, cnames) = section(cx, "coordinates", Sym::Coord, &mut syms);
    let (inf, inames) = section(cx, "inputs", Sym::Input, &mut syms);

    let empty = Fields::empty(root);
    let parameters = crate::params::parameters(
        cx,
        pf.as_ref().unwrap_or(&empty),
        &mut syms,
        overrides,
        &pnames,
        top.key("parameters").map_or(Span::new(0, 0), |k| k.span),
    );
    let coordinates = match &cf {
        Some(f) => crate::coords::coordinates(cx, f, &mut syms, &cnames),
        None => Vec::new(),
    };
    let inputs = match &inf {
        Some(f) => crate::coords::inputs(cx, f, &mut syms, &inames),
        None => Vec::new(),
    };
    if coordinates.is_empty() && cx.error_count() == 0 {
        let span = top.node.span;
        cx.error(
            Span::new(span.start, span.start),
            "coordinates",
            "the model has no coordinates",
            "declare at least one under `coordinates:`, such as `x: {unit: m}`",
        );
    }

    formulation_exclusive(cx, &top);
    let bodies = match top.get("bodies") {
        Some(n) => crate::planar::bodies(cx, n, &syms, &mut taken),
        None => Vec::new(),
    };
    // Each body's inertia is a component of its own, named as the body, so that everything
    // that reads components (energies, shares of M and K, blame, force() and energy()) sees it.
    let mut components: Vec<Component> = bodies
        .iter()
        .enumerate()
        .map(|(i, b)| Component {
            name: b.name.clone(),
            kind: ComponentKind::Body { body: i },
            path: b.path.clone(),
            span: b.span,
        })
        .collect();
    if let Some(n) = top.get("components") {
        components.extend(crate::components::components(
            cx, n, &syms, &mut taken, &bodies,
        ));
    }
    let lagrangian = top
        .get("lagrangian")
        .and_then(|n| crate::formulation::lagrangian(cx, n, &syms, &coordinates));
    let equations = match top.get("equations") {
        Some(n) => crate::formulation::equations(cx, n, &syms, &coordinates),
        None => Vec::new(),
    };
    let matrices = top
        .get("matrices")
        .and_then(|n| crate::formulation::matrices(cx, n, &syms, &coordinates));
    let simulate = top
        .get("simulate")
        .and_then(|n| crate::simulate::simulate(cx, n, &syms));
    unused_parameters(cx, &parameters);
    let warnings = cx
        .diags
        .iter()
        .filter(|d| d.severity == sulky_expr::Severity::Warning)
        .cloned()
        .collect();
    Some(Model {
        source: source.clone(),
        name,
        description,
        units: cx.units,
        parameters,
        coordinates,
        inputs,
        bodies,
        components,
        lagrangian,
        equations,
        matrices,
        simulate,
        warnings,
    })
}

/// A parameter that nothing reads, directly or through the parameters defined from it, is a
/// warning: a value that changes nothing is usually a misspelt name or a leftover.
fn unused_parameters(cx: &mut Ctx, parameters: &[crate::model::Parameter]) {
    if cx.error_count() > 0 {
        return;
    }
    let mut used: std::collections::HashSet<&str> = cx.read.iter().map(String::as_str).collect();
    // Definitions read what they are defined from: walk them from the last (dependency order).
    for p in parameters.iter().rev() {
        if used.contains(p.name.as_str()) {
            for (name, _) in p.expr.ast.identifiers() {
                used.insert(name);
            }
        }
    }
    let unused: Vec<(String, Span)> = parameters
        .iter()
        .filter(|p| !used.contains(p.name.as_str()))
        .map(|p| (p.name.clone(), p.expr.file_span()))
        .collect();
    for (name, span) in unused {
        cx.warning(
            span,
            &format!("parameters.{name}"),
            format!("parameter `{name}` is defined but nothing in the model uses it, so it changes nothing"),
            "use it in a component, an energy or an equation, or remove it (a sweep or optimisation over it would find no effect)",
        );
    }
}

fn version(cx: &mut Ctx, top: &Fields) {
    let Some(node) = top.get("sulky") else {
        return;
    };
    if !matches!(node.kind, crate::raw::Kind::Number) && node.text.trim() == "1" {
        cx.error(
            node.span,
            "sulky",
            "the format version is the number 1, not the text \"1\"",
            "write `sulky: 1` without quotes",
        );
    } else if node.text.trim() != "1" {
        cx.error(
            node.span,
            "sulky",
            format!("unsupported format version `{}`", node.text.trim()),
            "this sulky reads format version 1: write `sulky: 1`",
        );
    }
}

fn units(cx: &mut Ctx, top: &Fields) -> UnitSystem {
    let Some(node) = top.get("units") else {
        return UnitSystem::Si;
    };
    match cx.text(node, "units", "`si` or `none`") {
        Some("si") => UnitSystem::Si,
        Some("none") => UnitSystem::None,
        Some(other) => {
            let help = match crate::ctx::did_you_mean(other, ["si", "none"]) {
                Some(s) => format!("did you mean `{s}`?"),
                None => {
                    "write `units: si` (convert and check units) or `units: none` (plain numbers)"
                        .to_string()
                }
            };
            cx.error(
                node.text_span(),
                "units",
                format!("unknown unit system `{other}`"),
                &help,
            );
            UnitSystem::Si
        }
        None => UnitSystem::Si,
    }
}

/// Components and/or lagrangian, or equations, or matrices.
fn formulation_exclusive(cx: &mut Ctx, top: &Fields) {
    let present: Vec<&str> = [
        "bodies",
        "components",
        "lagrangian",
        "equations",
        "matrices",
    ]
    .into_iter()
    .filter(|k| top.get(k).is_some())
    .collect();
    for alone in ["equations", "matrices"] {
        if present.contains(&alone) && present.len() > 1 {
            let others: Vec<&str> = present.iter().copied().filter(|k| *k != alone).collect();
            if let Some(key) = top.key(alone) {
                cx.error(key.span, alone, format!("`{alone}` cannot be combined with {}", list(&others)), "a model uses bodies, components and/or lagrangian, or equations, or matrices: keep one formulation");
            }
            return;
        }
    }
    if present.is_empty() && cx.error_count() == 0 {
        cx.error(
            Span::new(top.node.span.start, top.node.span.start),
            "",
            "the model has no formulation",
            "add `components:` (with `bodies:` in the plane), `lagrangian:`, `equations:` or `matrices:`",
        );
    }
}

/// The file name without directories and extension.
fn stem(path: &str) -> String {
    std::path::Path::new(path)
        .file_stem()
        .map_or_else(|| path.to_string(), |s| s.to_string_lossy().into_owned())
}
