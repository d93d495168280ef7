//! The JSON outputs carry the fields their issues promise, with values that match the library.

mod common;

use common::run_json;

#[test]
fn fly_json_has_the_scored_fields() {
    let f = common::repo().join("scenarios/baseline.json");
    let j = run_json(&["fly", f.to_str().unwrap(), "--json"]);
    for k in [
        "range_ft",
        "downrange_ft",
        "crossrange_ft",
        "flight_time_s",
        "launch_energy_ft_lbf",
        "launch_airspeed_ft_s",
        "max_height_agl_ft",
        "min_airspeed_ft_s",
        "max_alpha_deg",
        "stalled",
        "steps",
        "rhs_evaluations",
        "integrator",
    ] {
        assert!(!j[k].is_null(), "missing {k}");
    }
    // Handout Eq. 2 at the rule maximum: V = sqrt(2 E g / W).
    let v = (2.0 * 20.0 * 32.174 / 1.100913202f64).sqrt();
    assert!((j["launch_airspeed_ft_s"].as_f64().unwrap() - v).abs() < 1e-12);
    assert_eq!(j["launch_energy_source"], "rule_maximum");
}

#[test]
fn modes_json_has_matrices_modes_and_cap() {
    let f = common::repo().join("scenarios/baseline.json");
    let all = run_json(&["modes", f.to_str().unwrap(), "--json", "--gravity", "32.17"]);
    // One shape for any number of files: an array, here of one analysis.
    assert_eq!(all.as_array().map(Vec::len), Some(1));
    let j = &all[0];
    assert!((j["V0_ft_s"].as_f64().unwrap() - 15.80216).abs() < 1e-4);
    assert!(j["cap"]["cap_per_s2"].as_f64().unwrap() > 0.0);
    for group in ["longitudinal", "lateral"] {
        let g = &j[group];
        assert_eq!(g["A"].as_array().unwrap().len(), 6);
        assert_eq!(g["B"][5].as_array().unwrap().len(), 6);
        for m in g["modes"].as_array().unwrap() {
            for k in [
                "name",
                "eigenvalues",
                "eigenvalues_per_s",
                "eigenvectors",
                "damping_rate_per_s",
            ] {
                assert!(!m[k].is_null(), "{group}: mode lacks {k}");
            }
            for k in [
                "damped_frequency_rad_s",
                "period_s",
                "damping_ratio",
                "natural_frequency_rad_s",
                "approximation",
                "handling_quality",
            ] {
                assert!(m.get(k).is_some(), "{group}: mode lacks the key {k}");
            }
            assert!(m["eigenvalues"][0]["re"].as_f64().is_some());
            if m["character"] != "neutral" {
                assert!(
                    m.get("time_to_99_percent_s").is_some() && m.get("doubling_time_s").is_some()
                );
                let a = &m["approximation"];
                assert!(
                    a["percent_error"].is_object() && a["damping_rate_per_s"].is_number(),
                    "{}",
                    m["name"]
                );
                assert!(m["handling_quality"]["criteria"].is_array());
            }
        }
    }
}
