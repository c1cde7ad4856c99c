//! The elliptical drop: the semi-axis `a(t)`, from the particles'
//! second moments (`⟨x²⟩ = a²/4` for a uniform ellipse), follows the exact ODE within 3 % up to its
//! first maximum.

use airwater_validate::theory::elliptical_drop;

#[test]
fn semi_axis_follows_the_exact_solution_to_its_first_maximum() {
    let case = airwater_case::load("elliptical-drop", &[]).unwrap();
    let mut sim = case.build().unwrap().simulation;
    let exact = elliptical_drop(1.0, 1.0, 1.0, 1.3, 1e-4);
    let t_max = exact
        .iter()
        .cloned()
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap()
        .0;
    let mut worst: f64 = 0.0;
    while sim.time < t_max {
        sim.step().unwrap();
        let fp = &sim.particles;
        let m: f64 = fp.mass.iter().sum();
        let cx: f64 = (0..fp.len()).map(|i| fp.mass[i] * fp.pos[i].x).sum::<f64>() / m;
        let x2: f64 = (0..fp.len())
            .map(|i| fp.mass[i] * (fp.pos[i].x - cx).powi(2))
            .sum::<f64>()
            / m;
        let a = 2.0 * x2.sqrt();
        let k = ((sim.time / 1e-4).round() as usize).min(exact.len() - 1);
        let err = a / exact[k].1 - 1.0;
        worst = worst.max(err.abs());
        if sim.step_count.is_multiple_of(100) {
            eprintln!(
                "t = {:.4}: a = {a:.4} vs {:.4} ({:+.2} %)",
                sim.time,
                exact[k].1,
                100.0 * err
            );
        }
    }
    eprintln!(
        "worst deviation of a(t) up to t = {t_max:.3} s: {:.2} %",
        100.0 * worst
    );
    assert!(worst < 0.03, "a(t) off by {:.2} %", 100.0 * worst);
}
