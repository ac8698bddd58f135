// rise_rs SCENE.json STEPS: the C interface from Rust, through bindings that bindgen generates
// from balloon.h (`bindgen balloon.h --allowlist-function 'balloon_.*' --allowlist-type 'balloon_.*'
// --allowlist-var 'BALLOON_.*' --size_t-is-usize -o balloon_sys.rs`, beside this file). Link with
// -lballoon_c.
// Prints the state, one `key value` per line, as examples/c/rise.c does.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case, dead_code)]
mod sys {
    include!("balloon_sys.rs");
}
use std::ffi::{CStr, CString};

fn check(status: sys::balloon_status) {
    if status != sys::balloon_status_BALLOON_OK {
        let msg = unsafe { CStr::from_ptr(sys::balloon_last_error()) };
        eprintln!("rise_rs: {}", msg.to_string_lossy());
        std::process::exit(2);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = CString::new(args.get(1).map(String::as_str).unwrap_or("scene.json")).unwrap();
    let steps: i32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    unsafe {
        let mut sim: *mut sys::balloon_sim = std::ptr::null_mut();
        check(sys::balloon_sim_create_file(path.as_ptr(), &mut sim));
        check(sys::balloon_sim_step(sim, steps));
        let mut d: sys::balloon_diagnostics = std::mem::zeroed();
        check(sys::balloon_sim_diagnostics(sim, &mut d));
        let n = sys::balloon_sim_vertex_count(sim);
        let mut xyz = vec![0.0f64; 3 * n];
        check(sys::balloon_sim_positions(sim, xyz.as_mut_ptr(), xyz.len()));
        let version = CStr::from_ptr(sys::balloon_version()).to_string_lossy();
        println!("version {}\nvertices {}\nsteps {}", version, n, d.steps);
        // %.9g as C prints it, so the listing compares with the command's time series
        println!("t {}\nvolume {}\ngauge {}\ncz {}\npopped {}", g9(d.time), g9(d.volume), g9(d.gauge),
                 g9(d.centroid[2]), d.popped);
        sys::balloon_sim_destroy(sim);
    }
}

// C's %.9g: 9 significant digits, exponent form outside 1e-4 .. 1e9, trailing zeros dropped.
fn g9(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let exp = x.abs().log10().floor() as i32;
    let e = format!("{:.8e}", x); // d.dddddddde±x, rounded to 9 digits
    let (mant, ex) = e.split_once('e').unwrap();
    let ex: i32 = ex.parse().unwrap();
    let exp = if ex != exp { ex } else { exp };
    if exp < -4 || exp >= 9 {
        let m = mant.trim_end_matches('0').trim_end_matches('.');
        format!("{}e{}{:02}", m, if exp < 0 { '-' } else { '+' }, exp.abs())
    } else {
        let decimals = (8 - exp).max(0) as usize;
        let s = format!("{:.*}", decimals, x);
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    }
}
