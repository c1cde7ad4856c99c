//! Input that must be refused, each with a message naming the key (or the file) and what is
//! allowed: case files that are streams or too large, overlong texts and `--set` values,
//! self-crossing shapes, bodies across walls or each other, a body with no shape or two, and
//! serde's messages in the case's words, with the words a word key allows.

use airwater_case::{BodyShape, MAX_CASE_BYTES, MAX_NAME_CHARS, load, parse};

mod common;

use common::{ORIGIN, assert_error as assert_refused, base, edited};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("airwater-input-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn case_files_are_read_only_from_regular_files_of_bounded_size() {
    for stream in ["/dev/zero", "/dev/urandom"] {
        if std::path::Path::new(stream).exists() {
            let e = load(stream, &[]).unwrap_err().to_string();
            assert!(
                e.starts_with(stream) && e.contains("not a regular file"),
                "{e}"
            );
        }
    }
    let dir = temp_dir("files");
    let e = load(dir.to_str().unwrap(), &[]).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    // A FIFO would block a reader, and feed it without end.
    let fifo = dir.join("case.fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let e = load(fifo.to_str().unwrap(), &[]).unwrap_err().to_string();
        assert!(
            e.contains("case.fifo") && e.contains("not a regular file"),
            "{e}"
        );
    }
    // A valid case padded with comments past 1 MiB: refused, naming the file and the limit.
    let big = dir.join("big.toml");
    let mut text = base();
    while (text.len() as u64) <= MAX_CASE_BYTES {
        text.push_str("# padding padding padding padding padding padding padding padding\n");
    }
    std::fs::write(&big, &text).unwrap();
    let e = load(big.to_str().unwrap(), &[]).unwrap_err().to_string();
    assert!(
        e.contains("big.toml") && e.contains("larger than 1 MiB"),
        "{e}"
    );
    // The same case within the limit loads.
    let small = dir.join("small.toml");
    std::fs::write(&small, base()).unwrap();
    assert!(load(small.to_str().unwrap(), &[]).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn texts_and_overrides_are_bounded() {
    let long = "n".repeat(MAX_NAME_CHARS + 1);
    let at_most = format!("at most {MAX_NAME_CHARS} characters");
    assert_refused(
        &edited("name = \"still-tank\"", &format!("name = \"{long}\"")),
        "name",
        &[&at_most],
    );
    assert_refused(
        &edited("name = \"water\"", &format!("name = \"{long}\"")),
        "fluid[0].name",
        &[&at_most],
    );
    assert_refused(
        &edited("name = \"half\"", &format!("name = \"{long}\"")),
        "probe[1].name",
        &[&at_most],
    );
    assert_refused(
        &format!(
            "{}\n[[body]]\nname = \"{long}\"\nposition = [0.5, 0.8]\ncircle = {{ radius = 0.05 }}\nmass = 1.0\n",
            base()
        ),
        "body[0].name",
        &[&at_most],
    );
    // A name of exactly the limit is fine.
    let edge = "n".repeat(MAX_NAME_CHARS);
    assert!(
        parse(
            &edited("name = \"half\"", &format!("name = \"{edge}\"")),
            ORIGIN,
            &[]
        )
        .is_ok()
    );
    let description = "d".repeat(5000);
    assert_refused(
        &edited(
            "description = \"0.6 m of water",
            &format!("description = \"{description}"),
        ),
        "description",
        &["at most 4096 bytes"],
    );
    // A huge `--set` value is refused before it is parsed or repeated in the message.
    let set = format!("name=\"{}\"", "x".repeat(100_000));
    let e = load("still-tank", &[set]).unwrap_err().to_string();
    assert!(e.contains("at most 65536") && e.len() < 400, "{e}");
}

#[test]
fn self_crossing_shapes_are_refused_naming_the_key() {
    let bow_tie = "[[0.1, 0.7], [0.9, 0.9], [0.9, 0.7], [0.1, 0.9]]";
    assert_refused(
        &format!(
            "{}\n[[region]]\nfluid = \"air\"\npolygon = {bow_tie}\n",
            base()
        ),
        "region[2].polygon",
        &["intersects itself"],
    );
    assert_refused(
        &format!(
            "{}\n[[wall]]\npoints = [[0.2, 0.2], [0.8, 0.8], [0.8, 0.2], [0.2, 0.8], [0.2, 0.2]]\n",
            base()
        ),
        "wall[1].points",
        &["crosses"],
    );
    assert_refused(
        &format!(
            "{}\n[[wall]]\npoints = [[0.2, 0.2], [0.8, 0.8], [0.8, 0.2], [0.2, 0.8]]\n",
            base()
        ),
        "wall[1].points",
        &["crosses"],
    );
    // An open polyline that turns back along a side, a repeated point, a closed square: fine.
    for points in [
        "[[0.2, 0.2], [0.8, 0.2], [0.8, 0.2], [0.8, 0.5]]",
        "[[0.2, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8], [0.2, 0.2]]",
    ] {
        let text = format!("{}\n[[wall]]\npoints = {points}\n", base());
        parse(&text, ORIGIN, &[]).unwrap_or_else(|e| panic!("{points}: {e}"));
    }
}

/// The still tank with an interior wall from (0.5, 0.1) up to (0.5, 0.9) and `body` appended.
fn with_baffle(body: &str) -> String {
    format!(
        "{}\n[[wall]]\npoints = [[0.5, 0.1], [0.5, 0.9]]\n\n[[body]]\n{body}\n",
        base()
    )
}

#[test]
fn a_body_across_a_wall_never_gets_to_run() {
    let across = with_baffle(
        "name = \"float\"\nposition = [0.5, 0.65]\nrectangle = { width = 0.2, height = 0.1 }\ndensity = 500.0",
    );
    assert_refused(
        &across,
        "body[0]",
        &["`float`", "lies across wall[1]", "(0.5000, 0.6"],
    );
    // Built directly from a case value, it is refused too (validation runs first).
    let mut case = parse(
        &with_baffle(
            "name = \"float\"\nposition = [0.62, 0.65]\nrectangle = { width = 0.2, height = 0.1 }\ndensity = 500.0",
        ),
        ORIGIN,
        &[],
    )
    .unwrap();
    case.bodies[0].position = [0.5, 0.65].into();
    let e = case.build().unwrap_err().to_string();
    assert!(e.contains("lies across wall[1]"), "{e}");
    // A circle across the wall.
    assert_refused(
        &with_baffle(
            "name = \"ball\"\nposition = [0.52, 0.65]\ncircle = { radius = 0.05 }\ndensity = 500.0",
        ),
        "body[0]",
        &["lies across wall[1]"],
    );
}

#[test]
fn a_body_flush_against_a_wall_is_valid() {
    // Its left face on the wall line, as a piston lies against its tube's walls.
    let flush = with_baffle(
        "name = \"float\"\nposition = [0.6, 0.65]\nrectangle = { width = 0.2, height = 0.1 }\ndensity = 500.0",
    );
    let case = parse(&flush, ORIGIN, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(case.bodies[0].shape, BodyShape::Rectangle(_)));
    // Turned by 90°: the same footprint turned, still flush.
    let turned = flush
        .replace("density = 500.0", "density = 500.0\nangle_deg = 90.0")
        .replace("width = 0.2, height = 0.1", "width = 0.1, height = 0.2");
    parse(&turned, ORIGIN, &[]).unwrap_or_else(|e| panic!("{e}"));
    // This wall has fluid on both sides, so its particles stand on its line, half a dx from the
    // body's first layer: the build refuses it by name rather than the run stopping at once.
    let e = case.build().unwrap_err().to_string();
    assert!(
        e.contains("key `body[0]`") && e.contains("wall[1]") && e.contains("flush"),
        "{e}"
    );
    let piston = load("piston", &[]).unwrap();
    assert!(piston.build().is_ok());
}

#[test]
fn overlapping_bodies_are_refused_naming_both() {
    let two = format!(
        "{}\n[[body]]\nname = \"a\"\nposition = [0.3, 0.8]\ncircle = {{ radius = 0.05 }}\ndensity = 500.0\n\n[[body]]\nname = \"b\"\nposition = [0.35, 0.8]\nrectangle = {{ width = 0.1, height = 0.1 }}\ndensity = 500.0\n",
        base()
    );
    assert_refused(&two, "body[1]", &["`b`", "overlaps body[0] (`a`)"]);
    // Side by side, touching: fine.
    let touching = two.replace("position = [0.35, 0.8]", "position = [0.4, 0.8]");
    parse(&touching, ORIGIN, &[]).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_body_has_exactly_one_shape_key() {
    let body = |shapes: &str| {
        format!(
            "{}\n[[body]]\nname = \"b\"\nposition = [0.5, 0.8]\n{shapes}\nmass = 1.0\n",
            base()
        )
    };
    assert_refused(&body(""), "body[0]", &["exactly one shape", "none"]);
    assert_refused(
        &body(
            "circle = { radius = 0.05 }\nwedge = { deadrise_deg = 30.0, breadth = 0.1, height = 0.1 }",
        ),
        "body[0]",
        &["exactly one shape", "`circle` and `wedge`"],
    );
    let case = parse(&body("circle = { radius = 0.05 }"), ORIGIN, &[]).unwrap();
    assert_eq!(case.bodies[0].shape.key(), "circle");
    // The shape key reads back as it was written.
    let text = case.to_toml();
    assert!(
        text.contains("[body.circle]") || text.contains("circle = "),
        "{text}"
    );
    assert_eq!(parse(&text, "case.toml", &[]).unwrap(), case);
}

#[test]
fn type_errors_name_the_kind_of_value_in_plain_words() {
    assert_refused(
        &edited("dx = 0.02", "dx = \"fine\""),
        "resolution.dx",
        &["invalid type", "expected a number", "line"],
    );
    assert_refused(
        &edited("[domain]\nmin = [0.0, 0.0]", "[domain]\nmin = 0.0"),
        "domain.min",
        &["expected an array"],
    );
    let e = load("still-tank", &["physics.wall_pressure=3".to_owned()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected true or false"), "{e}");
    let e = load("still-tank", &["resolution=2".to_owned()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("expected a table") && !e.contains("struct"),
        "{e}"
    );
}

/// A key that takes one of a few words, given a number or a boolean (in the file or by `--set`),
/// is refused with the words it allows.
#[test]
fn a_word_key_given_another_value_names_its_words() {
    let text = base().replace("[resolution]\n", "[resolution]\nrelax = false\n");
    assert_ne!(text, base());
    let e = parse(&text, ORIGIN, &[]).unwrap_err().to_string();
    assert!(
        e.contains("resolution.relax") && e.contains("`none` or `gas`"),
        "{e}"
    );
    for (set, key, word) in [
        ("output.snapshots=3", "output.snapshots", "`vtu`"),
        ("fluid.0.eos=true", "fluid[0].eos", "`tait`"),
    ] {
        let e = load("still-tank", &[set.to_string()])
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains(word), "{set}: {e}");
    }
}
