//! The interactive app, driven by accessibility labels with egui_kittest on
//! a bare egui context (no window, no GPU): sliders, mode switch, presets,
//! an invalid preset, pins, persistence, and a smoke run of every view on
//! every built-in preset.

#![cfg(feature = "gui")]

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use trackturn::app::{Tab, TrackturnApp};
use trackturn::params::Mode;

fn harness(app: TrackturnApp) -> Harness<'static, TrackturnApp> {
    Harness::builder()
        .with_size(egui::Vec2::new(1280.0, 720.0))
        .build_ui_state(|ui, app: &mut TrackturnApp| app.ui_root(ui), app)
}

/// The turning radius as the status line shows it ("Turning radius R = 65.71 cm", at the paper's 3.2 cm/s).
fn shown_radius(h: &Harness<'_, TrackturnApp>) -> f64 {
    let text = text_of(&h.get_by_label_contains("Turning radius R = "));
    let number = text
        .trim_start_matches("Turning radius R = ")
        .trim_end_matches(" cm");
    number
        .parse()
        .unwrap_or_else(|_| panic!("not a radius: {text:?}"))
}

/// The text of a label node (egui puts it in the accessible value or label).
fn text_of(node: &egui_kittest::Node<'_>) -> String {
    node.accesskit_node()
        .label()
        .filter(|l| !l.is_empty())
        .or_else(|| node.value())
        .unwrap_or_default()
}

/// Step until every curve is traced (at least two frames).
fn finish_curves(h: &mut Harness<'_, TrackturnApp>) {
    let mut steps = 0;
    while h.state().curve_progress().1 > 0 || steps < 2 {
        h.step();
        steps += 1;
        assert!(steps < 400, "curves never finished");
    }
}

fn converged_point(app: &TrackturnApp) -> &trackturn::OperatingPoint {
    let op = app.operating_state().expect("solved");
    assert!(op.solution.converged(), "{:?}", op.solution.report);
    op.solution.point.as_ref().unwrap()
}

#[test]
fn steering_ratio_slider_changes_the_turning_radius_shown() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let before = shown_radius(&h);
    assert!(
        (before - 65.71).abs() < 0.01,
        "model bulldozer at K = 1.6: {before}"
    );
    h.get_by_role_and_label(Role::Slider, "Steering ratio K")
        .set_value_accesskit(2.2);
    h.run_steps(2);
    let after = shown_radius(&h);
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 2.2);
    // The CLI's figure set: K = 2.2, i_o = 0.2 gives R = 38.32 cm.
    assert!((after - 38.32).abs() < 0.01, "{after}");
    assert!((converged_point(h.state()).turning_radius_cm - after).abs() < 0.005);
    // The curve of the new K is being traced or done, and listed.
    let (n, _) = h.state().curve_progress();
    assert_eq!(n, 3, "K = 2.2 is in the set already: 1.6, 2.2, 3.2");
}

/// Every soil constant is a slider (issue 9, item 1): moving the k1
/// slider re-solves, as the steering ratio's does, and its number box
/// shows the new value with its unit.
#[test]
fn the_k1_slider_re_solves_the_operating_point() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_label("Soil").click();
    h.run_steps(2);
    let before = shown_radius(&h);
    let k1_before = h.state().inputs.raw.soil.k1;
    h.get_by_role_and_label(Role::Slider, "k1")
        .set_value_accesskit(2.0 * k1_before);
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.soil.k1, 2.0 * k1_before);
    let after = shown_radius(&h);
    assert!((after - before).abs() > 0.05, "R {before} -> {after}");
    let pt = converged_point(h.state());
    assert!((pt.turning_radius_cm - after).abs() < 0.005);
    // A firmer soil sinks less: the outer track's sinkage at the idler falls.
    let mut p = trackturn::preset::load_builtin("model_bulldozer")
        .unwrap()
        .params;
    let base = trackturn::solve(&p).point.unwrap();
    p.soil.k1 *= 2.0;
    let firm = trackturn::solve(&p).point.unwrap();
    assert!(firm.outer.sinkage_front_cm < base.outer.sinkage_front_cm);
    assert!((firm.turning_radius_cm - pt.turning_radius_cm).abs() < 1e-6);
    // Every soil constant has its slider, labelled as in the table.
    for table in [
        trackturn::app::fields::SOIL_SINKAGE,
        trackturn::app::fields::SOIL_SHEAR,
        trackturn::app::fields::SOIL_SLIP_SINKAGE,
        trackturn::app::fields::SOIL_BULLDOZING,
    ] {
        for f in table {
            h.get_by_role_and_label(Role::Slider, f.label);
        }
    }
}

#[test]
fn drawbar_pull_mode_solves_for_the_outer_slip() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let t4_before = converged_point(h.state()).drawbar_pull_n;
    h.get_by_role_and_label(Role::RadioButton, "drawbar pull T4")
        .click();
    h.run_steps(2);
    // Switching keeps the operating point: T4 is seeded from the result.
    match h.state().inputs.raw.operation.mode {
        Mode::DrawbarPull(t4) => assert!((t4 - t4_before).abs() < 0.06, "{t4} vs {t4_before}"),
        m => panic!("mode is {m:?}"),
    }
    h.get_by_role_and_label(Role::Slider, "Drawbar pull T4")
        .set_value_accesskit(170.0);
    h.run_steps(2);
    let pt = converged_point(h.state());
    assert!(
        (pt.drawbar_pull_n - 170.0).abs() < 1e-6,
        "{}",
        pt.drawbar_pull_n
    );
    // More pull needs more slip than the 0.2 we started from (F2).
    assert!(
        pt.outer_slip > 0.25 && pt.outer_slip < 0.4,
        "{}",
        pt.outer_slip
    );
    let label = format!("i_o = {:.3}", pt.outer_slip);
    h.get_by_label_contains(&label);
}

#[test]
fn loading_a_preset_changes_the_inputs() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let w_before = h.state().inputs.raw.vehicle.weight_n;
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("m113_dry_sand").click();
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.inputs.source, "m113_dry_sand");
    assert_ne!(app.inputs.raw.vehicle.weight_n, w_before);
    let want = trackturn::preset::load_builtin("m113_dry_sand")
        .unwrap()
        .to_raw();
    assert_eq!(app.inputs.raw, want);
    // The solve followed the new inputs.
    let solved = &app.operating_state().unwrap().params;
    assert_eq!(solved.vehicle.weight_n, want.vehicle.weight_n);
    // The K slider shows the preset's K.
    let k = h
        .get_by_role_and_label(Role::Slider, "Steering ratio K")
        .accesskit_node()
        .numeric_value()
        .unwrap();
    assert_eq!(k, want.operation.steering_ratio);
}

#[test]
fn an_invalid_preset_shows_its_error_and_keeps_the_previous_state() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let raw_before = h.state().inputs.raw.clone();
    let r_before = shown_radius(&h);
    let cases = [
        ("broken.ron", "(name: \"x\", vehicle: (", "broken.ron"),
        (
            "negative.ron",
            &trackturn::preset::builtin()[0]
                .source
                .replace("weight_n: 582.0", "weight_n: -5.0"),
            "vehicle.weight_n = -5",
        ),
    ];
    for (name, text, expect) in cases {
        h.state_mut().open_preset_text(name, text);
        h.run_steps(2);
        let msg = text_of(&h.get_by_label_contains("Could not open"));
        assert!(msg.contains(expect), "{msg}");
        assert!(msg.contains("The inputs are unchanged"), "{msg}");
        assert_eq!(h.state().inputs.raw, raw_before);
        assert_eq!(shown_radius(&h), r_before);
    }
}

#[test]
fn an_invalid_value_is_shown_and_the_last_good_result_kept() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let r_before = shown_radius(&h);
    // A road roller outside the contact length: a cross-field rule.
    h.state_mut().inputs.raw.vehicle.road_roller_x_cm[0] = 40.0;
    h.run_steps(2);
    let err = h.state().input_error().expect("invalid").to_string();
    assert!(err.contains("road_roller_x_cm"), "{err}");
    h.get_by_label_contains("Invalid input:");
    h.get_by_label_contains("Showing the result of the last valid input");
    assert_eq!(shown_radius(&h), r_before);
    // Fixing it solves again.
    h.state_mut().inputs.raw.vehicle.road_roller_x_cm[0] = 6.0;
    h.run_steps(2);
    assert!(h.state().input_error().is_none());
    assert!(h.query_by_label_contains("Invalid input:").is_none());
}

#[test]
fn pin_then_clear() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Pin").click();
    h.run_steps(2);
    assert_eq!(h.state().pins().len(), 1);
    assert!(h.state().pins()[0].label.starts_with("pin 1: K 1.6"));
    h.get_by_label("1 pinned");
    // Move on; the pin stays as it was.
    h.get_by_role_and_label(Role::Slider, "Steering ratio K")
        .set_value_accesskit(3.0);
    h.run_steps(2);
    let pinned_r = h.state().pins()[0]
        .solution
        .point
        .as_ref()
        .unwrap()
        .turning_radius_cm;
    assert!((pinned_r - 65.71).abs() < 0.01);
    assert!(shown_radius(&h) < 50.0);
    h.get_by_role_and_label(Role::Button, "Clear pins").click();
    h.run_steps(2);
    assert!(h.state().pins().is_empty());
    assert!(h.query_by_label("1 pinned").is_none());
}

/// An in-memory eframe storage.
#[derive(Default)]
struct Memory(std::collections::HashMap<String, String>);

impl eframe::Storage for Memory {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn the_last_session_is_restored_with_a_way_back() {
    let mut app = TrackturnApp::default();
    app.inputs.raw.operation.steering_ratio = 2.7;
    app.inputs.curve_ks = vec![1.5, 2.5];
    app.view.tab = Tab::Tracks;
    let mut storage = Memory::default();
    eframe::App::save(&mut app, &mut storage);

    let restored = TrackturnApp::new(Some(&storage));
    assert_eq!(restored.persisted(), app.persisted());
    let mut h = harness(restored);
    h.run_steps(2);
    h.get_by_label("Restored from your last session.");
    h.get_by_label("Load the default preset").click();
    h.run_steps(2);
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 1.6);
    assert!(
        h.query_by_label("Restored from your last session.")
            .is_none()
    );

    // A stored state that no longer validates falls back to the default.
    let mut bad = app.persisted();
    bad.inputs.raw.vehicle.weight_n = -1.0;
    let mut storage = Memory::default();
    eframe::set_value(&mut storage, eframe::APP_KEY, &bad);
    let fallback = TrackturnApp::new(Some(&storage));
    assert_eq!(fallback.inputs.source, "model_bulldozer");
    assert!(fallback.message.as_ref().is_some_and(|m| m.error));
}

#[test]
fn curves_are_spread_over_frames_and_finish() {
    // At a 60 Hz frame interval (the desktop's), so the curve budget is the
    // app's 6.7 ms: with kittest's default 1/4 s step the budget is 40 ms
    // and the frame count depends on the machine's speed (this failed on
    // the unchanged code of 99c0c69 as well: 3 frames on a fast day).
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1280.0, 720.0))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(
            |ui, app: &mut TrackturnApp| app.ui_root(ui),
            TrackturnApp::default(),
        );
    h.step();
    let (n, pending) = h.state().curve_progress();
    assert_eq!(n, 3);
    assert!(pending > 0, "one frame does not trace three curves");
    h.get_by_label_contains("done, computing");
    let mut frames = 1;
    while h.state().curve_progress().1 > 0 {
        h.step();
        frames += 1;
        assert!(frames < 2000, "curves never finished");
    }
    assert!(frames > 3, "{frames}");
    h.step();
    h.get_by_label("curves: 3 of 3 done");
    // Nothing changed: nothing is recomputed.
    h.step();
    assert_eq!(h.state().perf.curve_points_last_frame, 0);
}

#[test]
fn smoke_every_view_on_every_builtin_preset() {
    for id in trackturn::preset::builtin_ids() {
        let mut h = harness(TrackturnApp::default());
        h.state_mut().load_builtin(id);
        for tab in [
            Tab::Overview,
            Tab::Curves,
            Tab::Tracks,
            Tab::TopView,
            Tab::Sensitivity,
        ] {
            h.state_mut().view.tab = tab;
            h.run_steps(8);
        }
        let app = h.state();
        assert_eq!(app.inputs.source, id);
        let op = app.operating_state().expect("solved");
        assert!(op.solution.converged(), "{id}: {:?}", op.solution.report);
        h.get_by_label_contains("Turning radius R = ");
    }
}

#[test]
fn a_share_link_opens_its_case_and_a_bad_one_falls_back() {
    let mut raw = trackturn::preset::load_builtin("m113_dry_sand")
        .unwrap()
        .to_raw();
    raw.operation.steering_ratio = 2.5;
    let link = format!("#{}", trackturn::share::encode(&raw));
    let mut h = harness(TrackturnApp::new_with_link(None, Some(&link)));
    h.run_steps(2);
    assert_eq!(h.state().inputs.raw, raw);
    assert_eq!(h.state().inputs.source, "shared link");
    assert!(h.state().share_error.is_none());
    // The app's own link is the case's.
    assert_eq!(
        h.state().share_fragment().as_deref(),
        Some(&link[1..]),
        "the link reproduces itself"
    );

    let mut h = harness(TrackturnApp::new_with_link(None, Some("#p=%%%")));
    h.run_steps(2);
    assert_eq!(h.state().inputs.source, "model_bulldozer");
    assert!(h.state().share_error.is_some());
    h.get_by_label_contains("This link could not be opened");
    // No fragment: the normal start.
    let app = TrackturnApp::new_with_link(None, Some("#"));
    assert!(app.share_error.is_none() && app.message.is_none());
}

#[test]
fn with_worker_threads_the_frame_only_solves_warm_and_the_slow_path_answers() {
    // The tractor on clay at K = 1.3, i_o = 0.1: Newton from the static
    // guess and the K homotopy fail (tests/physics.rs); the continuation
    // search finds the sane point. With worker threads the frame makes one
    // Newton run, says it is searching, and the slow-path thread's answer
    // replaces the result a few frames later; the curves come from the
    // curve workers.
    let mut app = TrackturnApp::default().with_worker_threads(2);
    app.load_builtin("rubber_track_tractor_clay");
    app.inputs.raw.operation.mode = Mode::OuterSlip(0.1);
    let mut h = harness(app);
    h.step();
    let first = h
        .state()
        .operating_state()
        .expect("solved")
        .solution
        .clone();
    // The frame's own Newton run from the static guess does not converge
    // here (tests/physics.rs); the slow path's thread may have answered
    // within the same frame (its cold solve, since the ramp in speed, can
    // take a few milliseconds only), else the frame says it is searching.
    if !first.converged() {
        h.get_by_label_contains("searching along the curve");
    }
    let start = std::time::Instant::now();
    loop {
        h.step();
        let op = h.state().operating_state().unwrap();
        if op.solution.converged() {
            break;
        }
        assert!(
            start.elapsed().as_secs() < 60,
            "the slow path never answered"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let pt = converged_point(h.state());
    let direct = trackturn::solve(&h.state().operating_state().unwrap().params);
    let d = direct.point.expect("the driver finds it too");
    assert!((pt.turning_radius_cm - d.turning_radius_cm).abs() < 1e-6 * d.turning_radius_cm);
    assert!(pt.warnings.is_empty());
    while h.state().curve_progress().1 > 0 {
        h.step();
        assert!(start.elapsed().as_secs() < 120, "the curves never finished");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.step();
    assert!(
        h.query_by_label_contains("searching along the curve")
            .is_none()
    );
}

/// Issue 9, item 5: Ctrl/Cmd+Z undoes the last input change and
/// Ctrl/Cmd+Shift+Z redoes it; the operating point follows.
#[test]
fn undo_and_redo_step_through_input_changes() {
    use egui::{Key, Modifiers};
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let r0 = shown_radius(&h);
    h.get_by_role_and_label(Role::Slider, "Steering ratio K")
        .set_value_accesskit(2.2);
    h.run_steps(3);
    let r1 = shown_radius(&h);
    let k1 = h.state().inputs.raw.soil.k1;
    h.state_mut().inputs.raw.soil.k1 = 2.0 * k1;
    h.run_steps(3);
    let r2 = shown_radius(&h);
    assert!(
        (r2 - r1).abs() > 0.05 && (r1 - r0).abs() > 1.0,
        "{r0} {r1} {r2}"
    );
    assert!(h.state().can_undo() && !h.state().can_redo());

    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.soil.k1, k1, "the k1 change undone");
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 2.2);
    assert!((shown_radius(&h) - r1).abs() < 0.005);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 1.6);
    assert!((shown_radius(&h) - r0).abs() < 0.005);
    assert!(!h.state().can_undo(), "back at the start");

    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 2.2);
    assert_eq!(h.state().inputs.raw.soil.k1, k1);
    // The Edit menu does the same.
    h.get_by_label("Edit").click();
    h.run_steps(2);
    h.get_by_label_contains("Redo").click();
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.soil.k1, 2.0 * k1);
    assert!((shown_radius(&h) - r2).abs() < 0.005);
    // A new change after an undo drops the redo.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(3);
    h.state_mut().inputs.raw.soil.n1 += 0.1;
    h.run_steps(3);
    assert!(!h.state().can_redo());
}

/// A whole slider drag is one undo step: dragging the K slider's handle
/// across several frames, then one Ctrl/Cmd+Z, gives back the K from
/// before the drag, not a value from the middle of it. And *Reset all*
/// is one step too.
#[test]
fn a_slider_drag_is_one_undo_step() {
    use egui::{Key, Modifiers, Pos2};
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let rect = h
        .get_by_role_and_label(Role::Slider, "Steering ratio K")
        .rect();
    // K = 1.6 of 1 … 5: the handle sits 15 % along the rail.
    let y = rect.center().y;
    let x0 = rect.left() + 0.15 * rect.width();
    h.drag_at(Pos2::new(x0, y));
    h.run_steps(1);
    let mut seen = vec![];
    for k in 1..=6 {
        h.hover_at(Pos2::new(x0 + 0.05 * rect.width() * k as f64 as f32, y));
        h.run_steps(2);
        seen.push(h.state().inputs.raw.operation.steering_ratio);
    }
    h.drop_at(Pos2::new(x0 + 0.3 * rect.width(), y));
    h.run_steps(3);
    let after = h.state().inputs.raw.operation.steering_ratio;
    assert!(after > 2.2, "dragged to {after} ({seen:?})");
    assert!(
        seen.windows(2).any(|w| w[0] != w[1]),
        "it moved during the drag: {seen:?}"
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 1.6);
    assert!(!h.state().can_undo());
    // Reset all, undone in one step.
    h.state_mut().inputs.raw.soil.k1 *= 3.0;
    h.state_mut().inputs.curve_ks = vec![1.3];
    h.run_steps(3);
    h.get_by_label("Edit").click();
    h.run_steps(2);
    h.get_by_label("Reset all").click();
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw, h.state().inputs.reference);
    assert_eq!(h.state().inputs.curve_ks, vec![1.6, 2.2, 3.2]);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(3);
    assert_eq!(h.state().inputs.curve_ks, vec![1.3]);
    assert_ne!(h.state().inputs.raw, h.state().inputs.reference);
}

/// Issue 9, item 3: every plot of the overview has a "?" beside its title;
/// a click shows what the plot shows, the equation behind it and what to
/// try (a click again hides it), without MODEL.md section numbers on
/// screen (those are in the hover text).
#[test]
fn each_plot_explains_itself_on_a_click() {
    let mut h = harness(TrackturnApp::default());
    // Once the curves are done the layout holds still (the legend strip
    // above the plots grows while they are traced), so a click lands.
    finish_curves(&mut h);
    let helps = h.query_all_by_label("?").count();
    assert!(
        helps >= 6,
        "{helps} help buttons (T4, R, M, i_i, two side views, top view)"
    );
    assert!(
        h.query_by_label_contains("What it shows: the pull at the hitch")
            .is_none()
    );
    h.query_all_by_label("?").next().unwrap().click();
    h.run_steps(2);
    let text = text_of(&h.get_by_label_contains("What it shows: the pull at the hitch"));
    assert!(text.contains("T4·cos α = ΣT3·cos θt"), "{text}");
    assert!(text.contains("Try:"), "{text}");
    assert!(!text.contains("MODEL.md"), "{text}");
    h.query_all_by_label("?").next().unwrap().click();
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("What it shows: the pull at the hitch")
            .is_none()
    );
}

/// Issue 9, item 6: one legend strip above the curve plots (no legend
/// inside a plot covers a curve), naming each K, each reason a stretch is
/// not physical and the operating point.
#[test]
fn one_legend_strip_names_the_curves_and_what_is_wrong() {
    let mut h = harness(TrackturnApp::default());
    finish_curves(&mut h);
    h.run_steps(2);
    h.get_by_label("K = 1.6 (current)");
    h.get_by_label("K = 2.2");
    h.get_by_label("operating point");
    // The K = 3.2 curve has stretches past its fold that are not a
    // physical steady turn; the strip says why, once each.
    let reasons: Vec<String> = h
        .query_all_by_label_contains("K = 3.2: ")
        .map(|n| text_of(&n))
        .collect();
    assert!(
        reasons.iter().any(|r| r == "K = 3.2: rolled over"),
        "{reasons:?}"
    );
    let mut unique = reasons.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), reasons.len(), "{reasons:?}");
}

/// Issue 9, item 6: *View → Presentation* makes text, lines and markers
/// larger for a projector (1.4 times as many pixels a point), hides the
/// numbers panel to leave the plots room, and goes back.
#[test]
fn presentation_mode_enlarges_everything_and_back() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    assert_eq!(h.ctx.zoom_factor(), 1.0);
    let before = h.ctx.pixels_per_point();
    h.get_by_label("View").click();
    h.run_steps(2);
    h.get_by_label("Presentation (projector)").click();
    h.run_steps(3);
    assert!(h.state().view.presentation);
    assert!(!h.state().view.show_numbers, "room for the plots");
    assert!((h.ctx.zoom_factor() - trackturn::app::PRESENTATION_ZOOM).abs() < 1e-6);
    let larger = h.ctx.pixels_per_point();
    assert!((larger / before - 1.4).abs() < 1e-4, "{before} -> {larger}");
    if h.query_by_label("Presentation (projector)").is_none() {
        h.get_by_label("View").click();
        h.run_steps(2);
    }
    h.get_by_label("Presentation (projector)").click();
    h.run_steps(3);
    assert!(!h.state().view.presentation);
    assert_eq!(h.ctx.zoom_factor(), 1.0);
}

/// Issue 9, item 6: at a phone's size (390 × 844) the app is one column:
/// the inputs collapsed above the plots (a tap opens them), each plot as
/// wide as the screen and none cut off at its right edge, no numbers
/// panel beside them; the K slider still re-solves.
#[test]
fn at_phone_size_the_app_is_one_column() {
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(390.0, 844.0))
        .build_ui_state(
            |ui, app: &mut TrackturnApp| app.ui_root(ui),
            TrackturnApp::default(),
        );
    h.run_steps(3);
    assert!(
        h.query_by_role_and_label(Role::Slider, "Steering ratio K")
            .is_none(),
        "the inputs start collapsed"
    );
    for title in ["Drawbar pull T4", "Turning radius R"] {
        let r = h.get_by_label(title).rect();
        // Its "?" button first, then the title, all inside the screen.
        assert!(r.left() < 60.0 && r.right() <= 390.0, "{title}: {r:?}");
    }
    // No numbers panel beside the plots.
    assert!(h.query_by_label("Operating point").is_none());
    let before = shown_radius(&h);
    h.get_by_label("Inputs").click();
    h.run_steps(2);
    let k = h.get_by_role_and_label(Role::Slider, "Steering ratio K");
    assert!(k.rect().right() <= 390.0, "{:?}", k.rect());
    // Inside the open panel, not scrolled out of it: above the status line
    // that follows the panel (the panel once opened 64 points tall).
    let status = h.get_by_label_contains("Turning radius R = ").rect();
    assert!(
        k.rect().bottom() < status.top(),
        "{:?} vs {status:?}",
        k.rect()
    );
    k.set_value_accesskit(2.2);
    h.run_steps(3);
    let after = shown_radius(&h);
    assert!((after - 38.32).abs() < 0.01, "{before} -> {after}");
}

/// The numbers panel shows every output of the table (`output::QUANTITIES`),
/// the per-track ones once for each track, with their values.
#[test]
fn the_numbers_panel_shows_every_output_of_the_table() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let pt = converged_point(h.state()).clone();
    for q in trackturn::output::QUANTITIES {
        let o = trackturn::output::Output::of(q);
        let want = if q.per_track() { 2 } else { 1 };
        let shown = h.query_all_by_label(&o.label()).count();
        // (≥: the inputs panel names the given quantity too.)
        assert!(shown >= want, "{} shown {shown} times", o.label());
    }
    let radius = trackturn::output::Output::of(&trackturn::output::TURNING_RADIUS);
    h.get_by_label(&format!("{:.2}", radius.value(&pt)));
}

/// `trackturn solve --format json` with `args`: the CLI's turning radius.
fn cli_radius(args: &[&str]) -> f64 {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .arg("solve")
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["turning_radius_cm"].as_f64().unwrap()
}

/// The number of "estimate" marks beside the soil fields.
fn estimate_marks(h: &Harness<'_, TrackturnApp>) -> usize {
    h.query_all_by_label("estimate").count()
}

/// A soil picked from the library replaces every soil field and no vehicle
/// or operation field; the shown R is the CLI's for `--soil`; the constants
/// the source lacks are marked "estimate" until edited; and a library
/// vehicle then gets the same soil converted for its track.
#[test]
fn picking_a_library_soil_changes_only_the_soil() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_label("Soil").click(); // open the soil section
    h.run_steps(2);
    assert_eq!(estimate_marks(&h), 0);
    let before = h.state().inputs.raw.clone();
    h.get_by_label("Library soil").click();
    h.run_steps(2);
    h.get_by_label_contains("LETE sand").click();
    h.run_steps(4);
    let after = h.state().inputs.raw.clone();
    assert_eq!(after.vehicle, before.vehicle);
    assert_eq!(after.operation, before.operation);
    let lete = trackturn::library::soil("lete_sand").unwrap();
    assert_eq!(after.soil, lete.for_vehicle(&after.vehicle).unwrap());
    let cli = cli_radius(&["--soil", "lete_sand"]);
    let pt = converged_point(h.state());
    assert!(
        (pt.turning_radius_cm - cli).abs() < 1e-9 * cli,
        "{} vs {cli}",
        pt.turning_radius_cm
    );
    assert!((shown_radius(&h) - cli).abs() < 0.005);
    // The 13 constants Table 2.3 lacks are marked as estimates.
    assert_eq!(estimate_marks(&h), lete.estimates().len());

    // The M113 on the same soil: k1 for its 38.1 cm track.
    h.get_by_label("Library vehicle").click();
    h.run_steps(2);
    h.get_by_label_contains("M113A1").click();
    h.run_steps(4);
    let m113 = h.state().inputs.raw.clone();
    assert_eq!(m113.vehicle.track_width_cm, 38.1);
    assert_eq!(m113.soil, lete.for_vehicle(&m113.vehicle).unwrap());
    assert_eq!(m113.operation, before.operation);
    let cli = cli_radius(&["--vehicle", "m113", "--soil", "lete_sand"]);
    assert!((converged_point(h.state()).turning_radius_cm - cli).abs() < 1e-9 * cli);
    // Undo goes back to the bulldozer on LETE sand, then to the paper's soil.
    h.state_mut().undo();
    h.run_steps(2);
    assert_eq!(h.state().inputs.raw, after);
    h.state_mut().undo();
    h.run_steps(2);
    assert_eq!(h.state().inputs.raw, before);
    assert_eq!(estimate_marks(&h), 0);
    // Redo, then edit an estimated constant: it becomes the user's number.
    h.state_mut().redo();
    h.run_steps(2);
    assert_eq!(estimate_marks(&h), lete.estimates().len());
    h.state_mut().inputs.raw.soil.k2 *= 1.5;
    h.run_steps(2);
    assert_eq!(estimate_marks(&h), lete.estimates().len() - 1);
}

/// A soil slider moved: the shown R is the CLI's for a preset file with
/// those numbers.
#[test]
fn a_soil_slider_gives_the_clis_radius_for_that_soil() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_label("Soil").click();
    h.run_steps(2);
    let a = h.state().inputs.raw.soil.shear_long.modulus_per_cm;
    h.get_by_role_and_label(Role::Slider, "aL")
        .set_value_accesskit(0.5 * a);
    h.run_steps(4);
    let raw = h.state().inputs.raw.clone();
    assert_eq!(raw.soil.shear_long.modulus_per_cm, 0.5 * a);
    let preset = trackturn::preset::Preset::try_from(raw).unwrap();
    let file = std::env::temp_dir().join(format!("trackturn_gui_{}.ron", std::process::id()));
    std::fs::write(&file, trackturn::preset::to_ron_string(&preset)).unwrap();
    let cli = cli_radius(&["--preset", file.to_str().unwrap()]);
    std::fs::remove_file(&file).ok();
    let pt = converged_point(h.state());
    assert!(
        (pt.turning_radius_cm - cli).abs() < 1e-6 * cli,
        "{} vs {cli}",
        pt.turning_radius_cm
    );
    assert!((shown_radius(&h) - cli).abs() < 0.005);
    assert!(
        (cli - cli_radius(&[])).abs() > 0.05,
        "the slider changed nothing"
    );
}

/// Every experiment opens from the menu with its case, its view and its
/// card; the result is the case's.
#[test]
fn each_experiment_opens_and_shows_its_case() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    for e in trackturn::experiments::all() {
        h.get_by_label("Experiments").click();
        h.run_steps(2);
        h.get_by_label(e.title).click();
        h.run_steps(4);
        let app = h.state();
        assert_eq!(app.experiment().map(|x| x.id), Some(e.id));
        let raw = e.case.raw_preset().unwrap();
        assert_eq!(app.inputs.raw, raw, "{}", e.id);
        let want = match e.focus {
            trackturn::experiments::Focus::Curves => Tab::Curves,
            trackturn::experiments::Focus::Tracks => Tab::Tracks,
            trackturn::experiments::Focus::Speed => Tab::Speed,
        };
        assert_eq!(app.view.tab, want, "{}", e.id);
        let params = trackturn::preset::Preset::try_from(raw).unwrap().params;
        let r = trackturn::solve(&params).point.unwrap().turning_radius_cm;
        assert!(
            (converged_point(app).turning_radius_cm - r).abs() < 1e-6 * r,
            "{}",
            e.id
        );
        h.get_by_label_contains(&format!("Experiment: {}", e.title));
        h.get_by_label_contains(e.change);
    }
    // The card closes.
    h.get_by_label("Close").click();
    h.run_steps(2);
    assert!(h.state().experiment().is_none());
}

/// The *Sensitivity* view's bars, top to bottom, as (label, elasticity)
/// from their accessible labels ("steering ratio K: elasticity -2.243").
fn shown_bars(h: &Harness<'_, TrackturnApp>) -> Vec<(String, f64)> {
    h.query_all_by_label_contains(": elasticity ")
        .map(|n| {
            let text = text_of(&n);
            let (name, e) = text
                .rsplit_once(": elasticity ")
                .unwrap_or_else(|| panic!("not a bar: {text:?}"));
            let e: f64 = e
                .parse()
                .unwrap_or_else(|_| panic!("not a number: {text:?}"));
            (name.to_string(), e)
        })
        .collect()
}

/// The bars the view should show for output `path` at the app's own
/// inputs and point, computed directly with `sensitivity::sensitivities`:
/// (label, elasticity), largest |elasticity| first.
fn direct_bars(app: &TrackturnApp, path: &str) -> Vec<(String, f64)> {
    use trackturn::app::plots::sensitivity::{input_name, ranked};
    let raw = app.inputs().raw.clone();
    let s = trackturn::sensitivity::sensitivities(&raw, converged_point(app)).unwrap();
    let k = s
        .outputs
        .iter()
        .position(|o| o.json_path() == path)
        .unwrap_or_else(|| panic!("no output {path}"));
    let (bars, _) = ranked(&s, k);
    bars.iter()
        .map(|p| (input_name(&p.parameter.name).label, p.elasticities[k]))
        .collect()
}

/// The shown bars are the direct computation's: the same inputs in the
/// same order for the top three, and each value to its three decimals.
fn assert_bars_agree(shown: &[(String, f64)], direct: &[(String, f64)]) {
    assert!(shown.len() >= 3, "{shown:?}");
    let names = |b: &[(String, f64)]| b.iter().take(3).map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(shown), names(direct), "top three");
    for ((name, e), (_, want)) in shown.iter().zip(direct) {
        assert!((e - want).abs() < 6e-4, "{name}: shown {e}, direct {want}");
    }
}

/// The *Sensitivity* tab (after *Top view*): nothing is computed before it
/// is opened; then a tornado of the elasticities of R, the 15 largest,
/// largest first and as `sensitivity::sensitivities` gives them; computed
/// once (not every frame); *show all* adds the other bars and the inputs
/// without one, with the reason.
#[test]
fn the_sensitivity_tab_shows_the_elasticities_of_r_largest_first() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(3);
    assert_eq!(h.state().sensitivity_runs(), 0, "not shown, not computed");
    assert!(shown_bars(&h).is_empty());
    h.get_by_label("Sensitivity").click();
    h.run_steps(3);
    assert_eq!(h.state().view.tab, Tab::Sensitivity);
    assert_eq!(h.state().sensitivity_runs(), 1);
    h.get_by_label("Sensitivity of the turning radius R to each input");
    let shown = shown_bars(&h);
    assert_eq!(shown.len(), 15, "{shown:?}");
    let direct = direct_bars(h.state(), "turning_radius_cm");
    assert_bars_agree(&shown, &direct);
    // The model bulldozer at K = 1.6: the steering ratio matters most, and
    // a tighter turn (smaller R) comes with more K.
    assert_eq!(shown[0].0, "steering ratio K");
    assert!(shown[0].1 < -1.0, "{:?}", shown[0]);
    for w in shown.windows(2) {
        assert!(w[0].1.abs() >= w[1].1.abs(), "{w:?}");
    }
    // The bar of a known parameter, by its label; its hover says more.
    h.get_by_label_contains("track gauge C: elasticity +");
    // Cached: more frames, no new computation.
    h.run_steps(5);
    assert_eq!(h.state().sensitivity_runs(), 1);
    // Show all: every bar, then the inputs without one, and why.
    h.get_by_label("show all 39 inputs").click();
    h.run_steps(2);
    let all = shown_bars(&h);
    assert_eq!(all.len(), direct.len());
    assert!(all.len() > 15);
    h.get_by_label("Inputs without a bar:");
    h.get_by_label("front idler radius r_idler: only draws the vehicle, no effect");
    h.get_by_label_contains("traction angle α: 0, so no elasticity; dR/dα = ");
    assert_eq!(h.state().sensitivity_runs(), 1);
}

/// Choosing another output in the view's chooser shows its elasticities:
/// another order, other values, again as the direct computation gives.
#[test]
fn choosing_another_output_changes_the_sensitivity_bars() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_label("Sensitivity").click();
    h.run_steps(3);
    let for_r = shown_bars(&h);
    h.get_by_label("Output:").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "inner slip i_i")
        .click();
    h.run_steps(3);
    assert_eq!(h.state().view.sensitivity_output, "inner_slip");
    h.get_by_label("Sensitivity of the inner slip i_i to each input");
    let for_slip = shown_bars(&h);
    assert_ne!(for_r, for_slip);
    let names = |b: &[(String, f64)]| b.iter().take(3).map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_ne!(names(&for_r), names(&for_slip), "another order");
    assert_bars_agree(&for_slip, &direct_bars(h.state(), "inner_slip"));
    // The same point: the choice needs no new computation.
    assert_eq!(h.state().sensitivity_runs(), 1);
}

/// Moving K re-solves the point and the view's sensitivities follow: new
/// values, those of a direct computation at the new point.
#[test]
fn the_sensitivities_follow_the_operating_point() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_label("Sensitivity").click();
    h.run_steps(3);
    let before = shown_bars(&h);
    h.get_by_role_and_label(Role::Slider, "Steering ratio K")
        .set_value_accesskit(2.2);
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.operation.steering_ratio, 2.2);
    assert_eq!(h.state().sensitivity_runs(), 2);
    let after = shown_bars(&h);
    assert_ne!(before, after);
    let k_of = |b: &[(String, f64)]| {
        b.iter()
            .find(|x| x.0 == "steering ratio K")
            .map(|x| x.1)
            .unwrap()
    };
    assert!(
        (k_of(&before) - k_of(&after)).abs() > 1e-2,
        "{before:?} {after:?}"
    );
    assert_bars_agree(&after, &direct_bars(h.state(), "turning_radius_cm"));
    // The cache is the app's: the state it shows is for the new point.
    let sens = h.state().sensitivities().expect("computed");
    assert_eq!(sens.raw.operation.steering_ratio, 2.2);
    assert_eq!(&sens.point, converged_point(h.state()));
}

/// At a phone's size the *Sensitivity* tab is in the one column too, its
/// bars as wide as the screen.
#[test]
fn at_phone_size_the_sensitivity_tab_fits_the_column() {
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(390.0, 844.0))
        .build_ui_state(
            |ui, app: &mut TrackturnApp| app.ui_root(ui),
            TrackturnApp::default(),
        );
    h.run_steps(3);
    h.get_by_label("Sensitivity").click();
    h.run_steps(3);
    let bars = shown_bars(&h);
    assert_eq!(bars.len(), 15);
    assert_eq!(bars[0].0, "steering ratio K");
    let r = h
        .get_by_label_contains("steering ratio K: elasticity")
        .rect();
    assert!(r.left() >= 0.0 && r.right() <= 390.0, "{r:?}");
}

/// Straight running (K = 1): the turning radius is infinite and has no
/// derivatives; the view says so in words and offers the other outputs,
/// which still have their bars.
#[test]
fn at_straight_running_the_sensitivity_view_says_why_r_has_no_bars() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.get_by_label("Sensitivity").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "Steering ratio K")
        .set_value_accesskit(1.0);
    h.run_steps(3);
    converged_point(h.state());
    assert!(shown_bars(&h).is_empty());
    h.get_by_label_contains("is infinite here (straight running)");
    h.state_mut().view.sensitivity_output = "inner_slip".into();
    h.run_steps(2);
    let bars = shown_bars(&h);
    assert!(!bars.is_empty());
    assert!(bars.iter().all(|b| b.0 != "steering ratio K"), "{bars:?}");
}

/// The sample data set of the README (30 rows: T4, R and i_i with σ).
const MEASUREMENTS: &str = include_str!("data/bulldozer_measurements.csv");

/// Step until the *Data and fit* window shows its agreement table.
fn finish_comparison(h: &mut Harness<'_, TrackturnApp>) {
    let mut steps = 0;
    while h.state().comparison().is_none() {
        h.step();
        steps += 1;
        assert!(steps < 400, "the comparison never finished");
    }
    h.run_steps(2);
}

/// Issue 10, item 2: importing measurements opens the *Data and fit*
/// window with one agreement row per measured quantity, computed over
/// frames to the same numbers as `measured::compare`; the points are drawn
/// and "measured" is in the legend.
#[test]
fn imported_measurements_show_their_agreement_with_the_model() {
    use trackturn::app::data::{fmt_value, unit_of};
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.state_mut()
        .import_measurements_text("bulldozer_measurements.csv", MEASUREMENTS);
    finish_comparison(&mut h);
    let m = trackturn::measured::parse_csv(MEASUREMENTS).unwrap();
    assert_eq!(h.state().measurements(), Some(&m));
    let params = h.state().operating_state().unwrap().params.clone();
    let direct = trackturn::measured::compare(&params, &m);
    let shown = h.state().comparison().unwrap();
    assert_eq!(shown.agreement, direct.agreement);
    assert_eq!(m.quantities.len(), 3);
    for (q, a) in m.quantities.iter().zip(&direct.agreement) {
        assert_eq!(a.n, 30);
        h.get_by_label(&fmt_value(a.rmsd, unit_of(q)));
    }
    h.get_by_label("mean rel. error");
    h.get_by_label_contains("measured (colour of its K");
    // Clear: the data and its window's table go.
    h.state_mut().clear_measurements();
    h.run_steps(2);
    assert!(h.state().measurements().is_none());
    assert!(h.query_by_label("mean rel. error").is_none());
}

/// A bad file names its line and column and changes nothing: the data
/// imported before and the inputs stay.
#[test]
fn a_bad_measurement_file_names_the_line_and_column_and_changes_nothing() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    h.state_mut()
        .import_measurements_text("good.csv", MEASUREMENTS);
    h.run_steps(2);
    let before = h.state().measurements().cloned();
    let inputs = h.state().inputs.clone();
    // Line 5 is the first data row: its third cell is not a number.
    let bad: String = MEASUREMENTS
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 4 {
                l.replacen("59.8718", "sixty", 1)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    h.state_mut().import_measurements_text("bad.csv", &bad);
    h.run_steps(2);
    let msg = h.state().message.clone().unwrap();
    assert!(msg.error, "{msg:?}");
    assert!(
        msg.text.contains("line 5, column 3"),
        "the message names the cell: {}",
        msg.text
    );
    h.get_by_label_contains("Could not import bad.csv: line 5, column 3");
    assert_eq!(h.state().measurements().cloned(), before);
    assert_eq!(h.state().inputs, inputs);
}

/// Frames until the model's comparison with the imported data is done
/// (the rows are traced along their curves over several frames; a click
/// while the window's status line still changes can miss its widget).
fn wait_for_comparison(h: &mut Harness<'_, TrackturnApp>) {
    let t = std::time::Instant::now();
    while h.state().comparison().is_none() {
        assert!(t.elapsed().as_secs() < 60, "the comparison did not finish");
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
    }
    h.run_steps(2);
}

/// Issue 10, item 3: tick a parameter, Fit (natively on a thread), the
/// results are those of `fit::fit`; Apply puts the estimate into the inputs
/// and one undo takes it back.
#[test]
fn a_fit_applied_sets_the_input_and_one_undo_restores_it() {
    use egui::{Key, Modifiers};
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    let truth = h.state().inputs.raw.soil.shear_lat.friction;
    h.state_mut().inputs.raw.soil.shear_lat.friction = 1.2 * truth;
    h.run_steps(3);
    let start = h.state().inputs.raw.clone();
    h.state_mut()
        .import_measurements_text("bulldozer_measurements.csv", MEASUREMENTS);
    h.run_steps(2);
    wait_for_comparison(&mut h);
    h.get_by_role_and_label(Role::CheckBox, "mrT").click();
    h.run_steps(2);
    h.get_by_label("1 free");
    h.get_by_role_and_label(Role::Button, "Fit")
        .click_accesskit();
    h.run_steps(2);
    assert!(
        h.state().fit_running() || h.state().fit_result().is_some(),
        "{:?}",
        h.state().message
    );
    let t = std::time::Instant::now();
    while h.state().fit_running() {
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
        assert!(t.elapsed().as_secs() < 60, "the fit never finished");
    }
    h.run_steps(2);
    let data = trackturn::measured::parse_csv(MEASUREMENTS).unwrap();
    let direct = trackturn::fit::fit(&start, &data, &["soil.shear_lat.friction"]).unwrap();
    let fitted = direct.parameters[0].value;
    let shown = h.state().fit_result().unwrap().as_ref().unwrap();
    assert_eq!(shown.parameters, direct.parameters);
    assert!((fitted - truth).abs() < 0.05 * truth, "{fitted} vs {truth}");
    h.get_by_label(&trackturn::app::data::fmt_value(fitted, ""));
    h.get_by_role_and_label(Role::Button, "Apply")
        .click_accesskit();
    h.run_steps(3);
    assert_eq!(h.state().inputs.raw.soil.shear_lat.friction, fitted);
    assert!(h.query_by_role_and_label(Role::Button, "Apply").is_none());
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(3);
    assert_eq!(
        h.state().inputs.raw.soil.shear_lat.friction,
        1.2 * truth,
        "one undo restores the value before the fit"
    );
    // The inputs no longer hold the estimate: Apply is offered again.
    h.get_by_role_and_label(Role::Button, "Apply");
}

/// While a fit runs the window shows its progress (model evaluations and
/// the misfit so far, from `fit::Progress`), and *Cancel* ends it: no
/// result, the inputs untouched, Fit offered again.
#[test]
fn a_running_fit_shows_its_progress_and_cancel_ends_it() {
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    for (get, factor) in [0.5, 1.2, 0.8].into_iter().enumerate() {
        let soil = &mut h.state_mut().inputs.raw.soil;
        let v = match get {
            0 => &mut soil.k1,
            1 => &mut soil.shear_long.friction,
            _ => &mut soil.shear_lat.friction,
        };
        *v *= factor;
    }
    h.run_steps(3);
    let inputs = h.state().inputs.clone();
    h.state_mut()
        .import_measurements_text("bulldozer_measurements.csv", MEASUREMENTS);
    h.run_steps(2);
    wait_for_comparison(&mut h);
    for label in ["k1", "mrL", "mrT"] {
        h.get_by_role_and_label(Role::CheckBox, label).click();
        h.run_steps(2);
    }
    h.get_by_label("3 free");
    h.get_by_role_and_label(Role::Button, "Fit")
        .click_accesskit();
    h.run_steps(2);
    let t = std::time::Instant::now();
    while h.query_by_label_contains(", misfit χ²").is_none() {
        assert!(
            h.state().fit_running(),
            "the fit ended before any progress was shown"
        );
        assert!(t.elapsed().as_secs() < 60, "no progress shown");
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.step();
    }
    h.get_by_role_and_label(Role::Button, "Cancel")
        .click_accesskit();
    h.run_steps(2);
    assert!(!h.state().fit_running());
    assert!(h.state().fit_result().is_none());
    assert!(h.query_by_role_and_label(Role::Button, "Cancel").is_none());
    assert!(h.query_by_label_contains("model evaluations").is_none());
    assert_eq!(h.state().inputs, inputs);
    h.get_by_role_and_label(Role::Button, "Fit");
}

/// At a phone's size the *Data and fit* window fits the screen: its table
/// and the Fit button inside the 390 points.
#[test]
fn at_phone_size_the_data_window_fits_the_screen() {
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(390.0, 844.0))
        .build_ui_state(
            |ui, app: &mut TrackturnApp| app.ui_root(ui),
            TrackturnApp::default(),
        );
    h.run_steps(2);
    h.state_mut()
        .import_measurements_text("bulldozer_measurements.csv", MEASUREMENTS);
    finish_comparison(&mut h);
    for label in ["mean rel. error", "quantity"] {
        let r = h.get_by_label(label).rect();
        assert!(r.left() >= 0.0 && r.right() <= 390.0, "{label}: {r:?}");
    }
    let fit = h.get_by_role_and_label(Role::Button, "Fit").rect();
    assert!(fit.left() >= 0.0 && fit.right() <= 390.0, "{fit:?}");
}

/// Issue 21, item 5: *View → SI (kN, m)* shows every number in SI: the
/// numbers panel's moment in kN·m, the status line's radius in m (the
/// file's cm / 100), and a slider of the inputs edits the SI value and
/// writes the file value back; the paper's model starts in the paper's
/// units, a real vehicle in SI (the default follows the vehicle).
#[test]
fn the_view_menu_switches_the_units_to_si() {
    use trackturn::units::{UnitChoice, UnitSystem};
    let mut h = harness(TrackturnApp::default());
    h.run_steps(2);
    assert_eq!(h.state().units(), UnitSystem::Paper, "the paper's model");
    assert!(
        h.query_by_label("kN·m").is_none(),
        "the paper's units first"
    );
    h.get_by_label("N·cm");
    h.get_by_label("View").click();
    h.run_steps(2);
    h.get_by_label("SI (kN, m)").click();
    h.run_steps(3);
    assert_eq!(h.state().view.units, UnitChoice::Fixed(UnitSystem::Si));
    h.get_by_label("kN·m");
    assert!(h.query_by_label("N·cm").is_none());
    let r_cm = converged_point(h.state()).turning_radius_cm;
    let text = text_of(&h.get_by_label_contains("Turning radius R = "));
    let r_m: f64 = text
        .trim_start_matches("Turning radius R = ")
        .trim_end_matches(" m")
        .parse()
        .unwrap_or_else(|_| panic!("not a radius in m: {text:?}"));
    assert!((r_m - r_cm / 100.0).abs() <= 5e-5, "{text} vs {r_cm} cm");
    // The cohesion's slider edits kPa and writes N/cm².
    h.get_by_label("Soil").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "mcL")
        .set_value_accesskit(2.5);
    h.run_steps(3);
    let c = h.state().inputs.raw.soil.shear_long.cohesion_n_per_cm2;
    assert!((c - 0.25).abs() < 1e-12, "{c}");
    // Following the vehicle: the M113 is shown in SI.
    let mut app = TrackturnApp::default();
    app.load_builtin("m113_dry_sand");
    let mut h = harness(app);
    h.run_steps(3);
    assert_eq!(h.state().units(), UnitSystem::Si);
    h.get_by_label("kN·m");
}
