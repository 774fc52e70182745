//! ISO 2631-1:1997 Table 3, the principal frequency weightings in one-third
//! octaves, as test data.
//!
//! The standard itself was not at hand. The values are two public
//! transcriptions of the table that agree with each other entry for entry
//! (0.1–80 Hz in an `ISO2631Analyzer` Python class, "Exact frequency
//! weightings from ISO 2631-1 Tables 3 and 4"; 0.1–400 Hz in an
//! `overall_aw_value` Python function, whose only difference is Wd at 315 Hz,
//! 0.64 for 0.638), and the issue's own quotes for Wk (0.5 Hz 418, 1 Hz 482,
//! 2 Hz 531, 4 Hz 967, 6.3 Hz 1054, 8 Hz 1036, 16 Hz 768, 80 Hz 132).
//!
//! What the tests found: the factors reproduce at the **nominal** band
//! frequencies (0.125, 0.16, …, 160 Hz), not at the exact centres
//! 10^(n/10) Hz (0.1259, 0.1585, …, 158.5 Hz): at the nominal frequencies
//! the definition meets every entry within 0.33 % but two (Wd at 10 Hz,
//! printed 212, is 201.7 by the definition and on the line of its
//! neighbours; Wd at 400 Hz is printed with two significant figures); at
//! the exact centres it misses by up to 2.5 %.

/// (band number n, nominal centre frequency Hz, Wk × 1000, Wd × 1000).
pub(super) const TABLE_3: [(i32, f64, f64, f64); 37] = [
    (-10, 0.1, 31.2, 62.4),
    (-9, 0.125, 48.6, 97.3),
    (-8, 0.16, 79.0, 158.0),
    (-7, 0.2, 121.0, 243.0),
    (-6, 0.25, 182.0, 365.0),
    (-5, 0.315, 263.0, 530.0),
    (-4, 0.4, 352.0, 713.0),
    (-3, 0.5, 418.0, 853.0),
    (-2, 0.63, 459.0, 944.0),
    (-1, 0.8, 477.0, 992.0),
    (0, 1.0, 482.0, 1011.0),
    (1, 1.25, 484.0, 1008.0),
    (2, 1.6, 494.0, 968.0),
    (3, 2.0, 531.0, 890.0),
    (4, 2.5, 631.0, 776.0),
    (5, 3.15, 804.0, 642.0),
    (6, 4.0, 967.0, 512.0),
    (7, 5.0, 1039.0, 409.0),
    (8, 6.3, 1054.0, 323.0),
    (9, 8.0, 1036.0, 253.0),
    (10, 10.0, 988.0, 212.0),
    (11, 12.5, 902.0, 161.0),
    (12, 16.0, 768.0, 125.0),
    (13, 20.0, 636.0, 100.0),
    (14, 25.0, 513.0, 80.0),
    (15, 31.5, 405.0, 63.2),
    (16, 40.0, 314.0, 49.4),
    (17, 50.0, 246.0, 38.8),
    (18, 63.0, 186.0, 29.5),
    (19, 80.0, 132.0, 21.1),
    (20, 100.0, 88.7, 14.1),
    (21, 125.0, 54.0, 8.63),
    (22, 160.0, 28.5, 4.55),
    (23, 200.0, 15.2, 2.43),
    (24, 250.0, 7.9, 1.26),
    (25, 315.0, 3.98, 0.638),
    (26, 400.0, 1.95, 0.31),
];

/// The exact one-third-octave centre 10^(n/10) Hz of band `n`.
pub(super) fn exact_centre_hz(n: i32) -> f64 {
    10f64.powf(f64::from(n) / 10.0)
}
