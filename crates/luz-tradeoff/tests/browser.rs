//! tradeoff.html in a real browser: headless Chromium, driven through chromedriver (W3C
//! WebDriver, spoken over HTTP with ureq), with JavaScript turned off, shows every chart and
//! every variant's image and difference (each decoded: a natural width), the scene's table, and
//! runs no script.
//!
//! Needs Debian's `chromium` and `chromium-driver`; without them the test fails under CI and is
//! skipped, saying so, elsewhere.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use clap::Parser;
use luz_tradeoff::run::{Args, run};
use serde_json::{Value, json};

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: Args,
}

/// chromedriver, stopped when dropped.
struct Driver(Child);

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `chromedriver` on a free port, once it answers; `None` when it or Chromium is not installed.
fn chromedriver() -> Option<(Driver, String)> {
    let installed = |tool: &str| {
        Command::new(tool)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    if !installed("chromedriver") || !installed("chromium") {
        return None;
    }
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    let child = Command::new("chromedriver")
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    let driver = Driver(child);
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "chromedriver did not listen on port {port}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    Some((driver, format!("http://127.0.0.1:{port}")))
}

/// A small run: practica2 at 160 × 120, two tiers, a sequence of two configurations.
fn tradeoff_run(out: &Path) {
    let scene = luz_test_support::path("scenes/practica2.toml");
    let cli = Cli::try_parse_from([
        "tradeoff",
        "--scene",
        scene.to_str().unwrap(),
        "--size",
        "160x120",
        "--tiers",
        "fragment,reference",
        "--frames",
        "1",
        "--no-scaling",
        "--sequence-length",
        "2",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    run(&cli.args, &luz_test_support::root()).unwrap_or_else(|e| panic!("{e}"));
}

/// A WebDriver session (W3C WebDriver over HTTP, JSON in and out), synchronous, on ureq: the few
/// commands this test sends. Deleted when dropped.
struct Session {
    agent: ureq::Agent,
    base: String,
}

/// W3C WebDriver's key of an element reference in a JSON answer.
const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

impl Session {
    /// A new session of the driver at `driver` (`http://127.0.0.1:PORT`).
    fn new(driver: &str, capabilities: Value) -> Session {
        let agent = ureq::AgentBuilder::new()
            .timeout(Duration::from_secs(120))
            .build();
        let body = json!({ "capabilities": { "alwaysMatch": capabilities } });
        let answer = answer(agent.post(&format!("{driver}/session")).send_json(body));
        let id = answer["sessionId"].as_str().expect("a session id");
        Session {
            base: format!("{driver}/session/{id}"),
            agent,
        }
    }

    fn get(&self, path: &str) -> Value {
        answer(self.agent.get(&format!("{}{path}", self.base)).call())
    }

    fn post(&self, path: &str, body: Value) -> Value {
        answer(
            self.agent
                .post(&format!("{}{path}", self.base))
                .send_json(body),
        )
    }

    fn goto(&self, url: &str) {
        self.post("/url", json!({ "url": url }));
    }

    /// The ids of the elements a CSS selector finds.
    fn find_all(&self, css: &str) -> Vec<String> {
        let found = self.post(
            "/elements",
            json!({ "using": "css selector", "value": css }),
        );
        found
            .as_array()
            .expect("a list of elements")
            .iter()
            .map(|e| e[ELEMENT].as_str().expect("an element id").to_string())
            .collect()
    }

    fn attribute(&self, element: &str, name: &str) -> Value {
        self.get(&format!("/element/{element}/attribute/{name}"))
    }

    fn property(&self, element: &str, name: &str) -> Value {
        self.get(&format!("/element/{element}/property/{name}"))
    }

    /// Whether the element is displayed (the displayedness of WebDriver's appendix, which
    /// chromedriver answers at `displayed`).
    fn is_displayed(&self, element: &str) -> bool {
        self.get(&format!("/element/{element}/displayed"))
            .as_bool()
            .expect("a boolean")
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = self.agent.delete(&self.base).call();
    }
}

/// A command's `value`, or a panic with the driver's error.
fn answer(response: Result<ureq::Response, ureq::Error>) -> Value {
    let body: Value = match response {
        Ok(r) => r.into_json().expect("a JSON answer"),
        Err(ureq::Error::Status(code, r)) => {
            let body: Value = r.into_json().unwrap_or(Value::Null);
            panic!("WebDriver answered {code}: {}", body["value"]);
        }
        Err(e) => panic!("WebDriver: {e}"),
    };
    body["value"].clone()
}

#[test]
fn the_report_page_shows_every_image_in_a_browser_without_javascript() {
    let Some((_driver, url)) = chromedriver() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium and chromedriver are needed: apt-get install -y chromium chromium-driver"
        );
        eprintln!(
            "skipped: no chromium or chromedriver (apt-get install -y chromium chromium-driver)"
        );
        return;
    };
    let out = tempfile::tempdir().unwrap();
    tradeoff_run(out.path());
    let browser = Session::new(
        &url,
        json!({
            "browserName": "chrome",
            "goog:chromeOptions": {
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
                "prefs": { "profile.managed_default_content_settings.javascript": 2 },
            },
        }),
    );
    let page = format!("file://{}", out.path().join("tradeoff.html").display());
    browser.goto(&page);
    assert_eq!(browser.get("/title"), "luz tradeoff");
    assert!(browser.find_all("script").is_empty());
    let images = browser.find_all("img");
    assert!(!images.is_empty(), "no image on the page");
    let mut shown = Vec::new();
    for img in &images {
        let src = browser
            .attribute(img, "src")
            .as_str()
            .unwrap_or_default()
            .to_string();
        let width = browser.property(img, "naturalWidth").as_f64();
        assert!(
            width.is_some_and(|w| w > 0.0),
            "{src}: not decoded (naturalWidth {width:?})"
        );
        assert!(browser.is_displayed(img), "{src} hidden");
        shown.push(src);
    }
    for file in [
        "practica2-chart.svg",
        "practica2-sequence.svg",
        "practica2-fragment.png",
        "practica2-fragment-difference.png",
        "practica2-fragment-uber-difference.png",
        "practica2-fragment-override-difference.png",
        "practica2-reference.png",
    ] {
        assert!(
            shown.iter().any(|s| s == file),
            "{file} not shown: {shown:?}"
        );
    }
    // The tiers' table: a header and a row per variant (fragment's 6, the reference).
    let rows = browser.find_all("h2#practica2 ~ table:first-of-type tr");
    assert_eq!(rows.len(), 1 + 7);
}
