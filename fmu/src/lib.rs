//! FMI 2.0 / 3.0 unit and C ABI (issue 3).
