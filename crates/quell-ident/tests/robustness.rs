//! Never a panic on any input: parsers on truncated and random bytes, identification on
//! degenerate signals.

use quell_ident::record::{Format, parse_record};
use quell_ident::{FreeDecayConfig, PencilConfig, identify_free_decay, identify_modes};
use quell_signal::white_noise;

/// Deterministic pseudo-random bytes (64-bit LCG, Knuth's MMIX constants).
fn bytes(seed: u64, n: usize) -> Vec<u8> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 56) as u8
        })
        .collect()
}

#[test]
fn parsers_survive_truncation_and_random_bytes() {
    let lvm = "LabVIEW Measurement\t\nSeparator\tTab\nX_Columns\tOne\n***End_of_Header***\t\n\nChannels\t1\t\nDelta_X\t0.001\t\n***End_of_Header***\t\t\nX_Value\ty\tComment\n0\t1\t\n0.001\t2\t\n";
    let csv = "t;y\n0,0;1,5\n0,1;2\n";
    for (text, format) in [(lvm, Format::Lvm), (csv, Format::Csv)] {
        for len in 0..=text.len() {
            let _ = parse_record(&text.as_bytes()[..len], format);
        }
    }
    for seed in 0..300 {
        let b = bytes(seed, (seed as usize * 7) % 400);
        for format in [Format::Csv, Format::Lvm, Format::Tdms] {
            let _ = parse_record(&b, format);
        }
        let mut tdms = b"TDSm".to_vec();
        tdms.extend(&b);
        let _ = parse_record(&tdms, Format::Tdms);
    }
}

#[test]
fn identification_survives_degenerate_signals() {
    let config = FreeDecayConfig::default();
    let mut cases: Vec<Vec<f64>> = (0..40).map(|n| white_noise(1.0, n, n as u64)).collect();
    cases.push(vec![0.0; 1000]);
    cases.push(vec![1e300; 1000]);
    cases.push((0..1000).map(|i| if i == 500 { 1.0 } else { 0.0 }).collect());
    cases.push((0..1000).map(|i| i as f64).collect());
    cases.push((0..1000).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect());
    for x in &cases {
        let _ = identify_free_decay(x, 1000.0, &config);
        let _ = identify_modes(x, 1000.0, &PencilConfig::default());
    }
    for fs in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(identify_free_decay(&cases[30], fs, &config).is_err());
        assert!(identify_modes(&cases[30], fs, &PencilConfig::default()).is_err());
    }
}
