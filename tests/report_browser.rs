//! The HTML report in a real browser: `mottrack run` on the bundled benchmark (and on the
//! three MOT17 sequences with features, every built-in tracker), `mottrack report`, then
//! headless Chromium opens the page at 1400 px. It must load with no script error, no
//! console error and no network request; the metrics table has one row per (tracker,
//! sequence) plus one combined row per tracker; every plot is there (bars and alpha curves
//! per sequence and combined, a timeline per tracker and sequence behind its toggle); every
//! in-page link has its target. Layout, not only content: nothing overflows 1400 px
//! horizontally (timelines opened too), every legend shows every tracker, legend entries and
//! bar labels do not overlap. Screenshots at 1400 px are kept in `target/artifacts/` (or
//! `$MOTTRACK_ARTIFACTS`), which CI keeps.
//!
//! Without a `chromium` on PATH the test skips with a message, unless
//! `MOTTRACK_REQUIRE_SHARED=1` (CI), where it fails ([`common::program`]): `.ci/run`
//! installs Chromium.

mod common;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn chromium() -> Option<PathBuf> {
    common::program(&["chromium", "chromium-browser"], "the browser test of the HTML report needs it")
}

/// Runs headless Chromium with `extra` arguments on `page`; returns (stdout, stderr).
fn run_chromium(browser: &Path, profile: &Path, extra: &[String], page: &Path) -> (String, String) {
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    let stdout = child.stdout.take().unwrap();
    let stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || std::io::read_to_string(stdout).unwrap_or_default());
    let err = std::thread::spawn(move || std::io::read_to_string(stderr).unwrap_or_default());
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            panic!("chromium did not finish within 180 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    (out.join().unwrap(), err.join().unwrap())
}

/// Collects errors and, after load, the facts the test checks into `<pre id="probe">`.
const PROBE: &str = r##"<script>
window.__errors = [];
window.addEventListener('error', function (e) { window.__errors.push('error: ' + e.message); }, true);
(function () {
  var original = console.error;
  console.error = function () { window.__errors.push('console.error: ' + Array.prototype.join.call(arguments, ' ')); original.apply(console, arguments); };
})();
window.addEventListener('load', function () {
  var closedScroll = document.documentElement.scrollWidth;
  document.querySelectorAll('details').forEach(function (d) { d.open = true; });
  var overlaps = function (a, b) { return a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5; };
  var legends = [], clashes = [];
  document.querySelectorAll('figure[data-plot="bars"] svg, figure[data-plot="alpha"] svg').forEach(function (svg) {
    var texts = Array.prototype.slice.call(svg.querySelectorAll('text'));
    var box = svg.getBoundingClientRect();
    legends.push(texts.map(function (t) { return t.textContent.trim(); }));
    var labels = texts.filter(function (t) { var x = t.textContent.trim(); return /^-?\d+\.\d$/.test(x) || window.__trackers.indexOf(x) >= 0; });
    if (labels.length < window.__trackers.length) clashes.push('labels not found: ' + labels.length);
    for (var i = 0; i < labels.length; i++) {
      var a = labels[i].getBoundingClientRect();
      if (a.right > box.right + 0.5 || a.left < box.left - 0.5) clashes.push('outside: ' + labels[i].textContent.trim());
      for (var j = i + 1; j < labels.length; j++) {
        if (overlaps(a, labels[j].getBoundingClientRect())) clashes.push(labels[i].textContent.trim() + ' / ' + labels[j].textContent.trim());
      }
    }
  });
  var rows = document.querySelectorAll('#metrics-table tbody tr');
  var pairs = [], combined = [];
  rows.forEach(function (r) { (r.dataset.sequence === 'COMBINED' ? combined : pairs).push(r.dataset.tracker + '|' + r.dataset.sequence); });
  var count = function (kind) { return document.querySelectorAll('figure[data-plot="' + kind + '"] svg').length; };
  var broken = [];
  document.querySelectorAll('a[href^="#"]').forEach(function (a) { if (!document.getElementById(a.getAttribute('href').slice(1))) broken.push(a.getAttribute('href')); });
  var external = [];
  document.querySelectorAll('[src], link[href], a[href]:not([href^="#"])').forEach(function (e) { external.push(e.outerHTML.slice(0, 80)); });
  var probe = document.createElement('pre');
  probe.id = 'probe';
  probe.textContent = JSON.stringify({
    rows: rows.length, pairs: pairs, combined: combined,
    bars: count('bars'), alpha: count('alpha'), timeline: count('timeline'),
    marks: document.querySelectorAll('figure[data-plot="timeline"] a.mark').length,
    svgWidth: Array.prototype.map.call(document.querySelectorAll('figure svg'), function (s) { return s.getBoundingClientRect().width; }),
    scrollWidth: Math.max(closedScroll, document.documentElement.scrollWidth), innerWidth: window.innerWidth,
    legends: legends, clashes: clashes,
    broken: broken, external: external, errors: window.__errors
  });
  document.body.appendChild(probe);
});
</script>"##;

fn unescape(text: &str) -> String {
    text.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&amp;", "&")
}

/// Where screenshots go: `$MOTTRACK_ARTIFACTS`, else `target/artifacts` (kept by CI).
fn artifacts() -> PathBuf {
    let dir = std::env::var_os("MOTTRACK_ARTIFACTS")
        .map(PathBuf::from)
        .unwrap_or_else(|| common::root().join("target/artifacts"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Reports on `results`, opens the page in Chromium at 1400 px and checks it (see the module
/// documentation); the screenshot is saved as `artifacts()/<name>.png`.
fn check_report(browser: &Path, mot_dir: &Path, results: &Path, dir: &Path, name: &str) {
    let report = dir.join("report");
    common::results_command(&["report"], mot_dir, results).arg("--out").arg(&report).assert().success();
    let page = report.join("index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    for needle in ["<script", "<link", "<img", "<iframe", "@import", "url("] {
        assert!(!html.contains(needle), "the page must be self-contained, found {needle}");
    }

    // The trackers and sequences, from explain.
    let explain = common::on_results(&["explain", "--format", "json", "--kind", "idsw"], mot_dir, results);
    let explain: Value = serde_json::from_str(&explain).unwrap();
    let mut switches = 0;
    let mut trackers = Vec::new();
    let mut sequences = Vec::new();
    for t in explain["trackers"].as_array().unwrap() {
        trackers.push(t["name"].as_str().unwrap().to_string());
        for s in t["sequences"].as_array().unwrap() {
            switches += s["totals"]["IDSW"].as_u64().unwrap();
            let name = s["name"].as_str().unwrap().to_string();
            if !sequences.contains(&name) {
                sequences.push(name);
            }
        }
    }
    assert_eq!(trackers.len(), 10, "every built-in tracker: {trackers:?}");
    assert_eq!(sequences.len(), 3);
    assert!(switches > 0);

    // The page with the probe script, in the same folder.
    let probe_page = report.join("probe.html");
    let names = format!("<script>window.__trackers = {};</script>", serde_json::to_string(&trackers).unwrap());
    std::fs::write(&probe_page, html.replacen("<head>", &format!("<head>\n{names}\n{PROBE}"), 1)).unwrap();
    let profile = dir.join("profile");
    std::fs::create_dir_all(&profile).unwrap();
    let window = "--window-size=1400,3000".to_string();
    let (dom, log) = run_chromium(
        browser,
        &profile,
        &["--dump-dom".into(), "--virtual-time-budget=5000".into(), "--hide-scrollbars".into(), window.clone()],
        &probe_page,
    );
    let marker = "<pre id=\"probe\">";
    let start =
        dom.find(marker).unwrap_or_else(|| panic!("the probe did not run; chromium said:\n{log}")) + marker.len();
    let end = dom[start..].find("</pre>").expect("the probe output ends") + start;
    let probe: Value = serde_json::from_str(&unescape(&dom[start..end])).expect("the probe output parses");
    assert_eq!(probe["errors"], serde_json::json!([]), "script or console errors");
    for line in log.lines() {
        let lower = line.to_lowercase();
        assert!(
            !(line.contains("CONSOLE") && (lower.contains("error") || lower.contains("uncaught"))),
            "console error: {line}"
        );
        assert!(!line.contains("net::ERR_"), "a network request failed: {line}");
    }
    assert_eq!(probe["external"], serde_json::json!([]), "no external resources");
    assert_eq!(probe["broken"], serde_json::json!([]), "in-page links without a target");
    let pairs: Vec<String> =
        probe["pairs"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    assert_eq!(pairs.len(), trackers.len() * sequences.len(), "one row per (tracker, sequence): {pairs:?}");
    for t in &trackers {
        for s in &sequences {
            assert!(pairs.contains(&format!("{t}|{s}")), "no row for {t} on {s}");
        }
    }
    assert_eq!(probe["combined"].as_array().unwrap().len(), trackers.len());
    assert_eq!(probe["rows"].as_u64().unwrap() as usize, trackers.len() * (sequences.len() + 1));
    assert_eq!(probe["bars"].as_u64().unwrap() as usize, sequences.len() + 1, "bars per sequence and combined");
    assert_eq!(
        probe["alpha"].as_u64().unwrap() as usize,
        sequences.len() + 1,
        "alpha curves per sequence and combined"
    );
    assert_eq!(probe["timeline"].as_u64().unwrap() as usize, trackers.len() * sequences.len(), "a timeline per pair");
    // Marks where the top events link (every link has its target, checked above).
    let marks = probe["marks"].as_u64().unwrap();
    assert!(marks > 0 && marks <= 25 * trackers.len() as u64, "{marks} marks");
    for width in probe["svgWidth"].as_array().unwrap() {
        assert!(width.as_f64().unwrap() > 300.0, "every plot is rendered at a readable size: {width}");
    }

    // Layout: nothing wider than the window, every tracker in every legend, no clashes.
    let (scroll, inner) = (probe["scrollWidth"].as_f64().unwrap(), probe["innerWidth"].as_f64().unwrap());
    assert_eq!(inner, 1400.0);
    assert!(scroll <= inner, "the page is {scroll} px wide at a {inner} px window");
    let legends = probe["legends"].as_array().unwrap();
    assert_eq!(legends.len(), 2 * (sequences.len() + 1));
    for texts in legends {
        for t in &trackers {
            assert!(texts.as_array().unwrap().iter().any(|x| x == t), "{t} missing from a legend: {texts}");
        }
    }
    assert_eq!(probe["clashes"], serde_json::json!([]), "overlapping legend entries or bar labels");

    // The screenshot, of the page itself.
    let screenshot = artifacts().join(format!("{name}.png"));
    let (_, log) = run_chromium(
        browser,
        &profile,
        &[format!("--screenshot={}", screenshot.display()), "--hide-scrollbars".into(), window],
        &page,
    );
    let png = std::fs::read(&screenshot).unwrap_or_else(|e| panic!("no screenshot ({e}); chromium said:\n{log}"));
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "the screenshot is a PNG");
    assert!(png.len() > 50_000, "the screenshot has content ({} bytes)", png.len());
    eprintln!("screenshot: {}", screenshot.display());
}

#[test]
fn the_report_loads_in_chromium_with_every_table_row_and_plot() {
    let Some(browser) = chromium() else { return };
    let dir = tempfile::tempdir().unwrap();
    let (mot_dir, results) = common::bundled_results(dir.path());
    check_report(&browser, &mot_dir, &results, dir.path(), "report-bundled-1400");
}

#[test]
fn the_mot17_report_fits_1400_px_with_every_tracker_in_its_legends() {
    let Some(shared) = common::shared_with(&["data/MOT17/train", "data/detections/MOT17_train", "data/cmc"]) else {
        return;
    };
    let Some(browser) = chromium() else { return };
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    common::mot17_run(&shared, &results, &["--quiet", "--no-eval"]).assert().success();
    check_report(&browser, &shared.join("data/MOT17/train"), &results, dir.path(), "report-mot17-1400");
}
