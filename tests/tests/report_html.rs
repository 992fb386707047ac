//! `report.html` of the Corail: self-contained, with every figure inline, the tables and the
//! plots' units, reference lines and flange clearance; and, where Chromium is installed, a
//! headless screenshot of it that is not blank.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use engine::pipeline::{RunOptions, run_model};
use engine_tests::repo_path;

/// The Corail run once for this file's tests (its whole record: about a second in release).
fn corail() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        run_model(&RunOptions {
            model: repo_path("models/corail.yaml"),
            out_dir: Some(dir.path().to_path_buf()),
            ..RunOptions::default()
        })
        .unwrap_or_else(|f| panic!("{}", f.error.render()));
        dir
    })
    .path()
}

#[test]
fn report_html_is_self_contained_with_every_figure_inline() {
    let dir = corail();
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    // nothing loaded from anywhere: no image, script, style sheet or font reference
    for bad in [
        "<img", "<script", "<link", "src=", "@import", "url(http", "url(file", "<iframe",
    ] {
        assert!(!html.contains(bad), "report.html holds {bad}");
    }
    // every figure report.md names is inline, once, with its own clip path
    let figures: Vec<&str> = md
        .lines()
        .filter_map(|l| l.strip_prefix("!["))
        .filter_map(|l| l.split_once("](").map(|(_, s)| s.trim_end_matches(')')))
        .collect();
    assert_eq!(figures.len(), 8, "{figures:?}");
    assert_eq!(html.matches("<svg").count(), figures.len());
    for k in 1..=figures.len() {
        assert_eq!(
            html.matches(&format!("id=\"plotclip{k}\"")).count(),
            1,
            "figure {k}"
        );
    }
    assert!(!html.contains("Figure not available"));
    // the tables as HTML, the statistics among them
    assert!(html.contains("<th>RMS</th>") && html.contains("<th>max abs</th>"));
    assert!(html.contains("<td>front.contact1.left.N</td><td>normal force</td><td>kN</td>"));
    assert!(html.contains("<th>mode</th>"));
}

#[test]
fn plots_carry_quantities_units_references_and_the_flange_clearance() {
    let dir = corail();
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let lateral = read("time_lateral.svg");
    assert!(lateral.contains(">lateral displacement [mm]<"));
    assert!(lateral.contains(">distance [m]<") && lateral.contains(">time [s]<"));
    // ± the flange clearance of S1002 on 54E1 1:20 (the contact reaches the flange at 6.3 mm)
    assert!(lateral.contains(">flange clearance ±6.3 mm<"), "{lateral}");
    assert!(lateral.contains(">+6.3 mm<") && lateral.contains(">−6.3 mm<"));
    let loads = read("time_ws_loads.svg");
    assert!(loads.contains(">normal force [kN]<"));
    assert!(!loads.contains("flange clearance"));
    // the time axis ends with the record (57.52 s): no tick label past 50 s
    assert!(lateral.contains(">50<") && !lateral.contains(">60<"));
    let psd = read("psd_wheelset_lateral.svg");
    assert!(
        psd.contains(">PSD of lateral acceleration [(m/s²)²/Hz]<"),
        "{psd}"
    );
    assert!(psd.contains(">frequency [Hz]<"));
    // the published frequencies as dashed lines with their tags, named in the legend
    assert!(psd.contains(">4.93<") && psd.contains(">4.38<"));
    assert!(psd.contains(">measurement (Touati et al. 2018)<"));
    assert!(psd.contains("stroke-dasharray"));
    // statistics in SI beside the report
    let stats = read("statistics.csv");
    assert!(stats.starts_with("channel,unit,mean,rms,std,max_abs,min,max\n"));
    let row = stats
        .lines()
        .find(|l| l.starts_with("front.contact1.left.N,N,"))
        .unwrap();
    let mean: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
    // a Corail wheel load: about 55 kN
    assert!((50e3..60e3).contains(&mean), "{row}");
}

/// One broad hump is one peak: the bogie's vertical acceleration around its bounce mode
/// (7.8–8.4 Hz, three local maxima without the prominence criterion) is listed once.
#[test]
fn the_bogie_bounce_hump_is_one_peak() {
    let md = std::fs::read_to_string(corail().join("report.md")).unwrap();
    let row = md.lines().find(|l| l.starts_with("| bogie_az |")).unwrap();
    let near_8: usize = row
        .split(['|', ','])
        .filter_map(|c| c.trim().split(' ').next()?.parse::<f64>().ok())
        .filter(|f| (7.5..8.7).contains(f))
        .count();
    assert_eq!(near_8, 1, "{row}");
}

fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| {
            ["chromium", "chromium-browser", "google-chrome"]
                .into_iter()
                .map(move |b| d.join(b))
        })
        .find(|p| p.is_file())
}

/// A headless screenshot of report.html (as `scripts/report_screenshot.sh` takes it) shows
/// the page: text, axes and coloured curves from top to bottom, not a blank canvas. Skipped,
/// with a message, where Chromium is not installed.
#[test]
fn a_headless_screenshot_of_the_report_is_not_blank() {
    let Some(browser) = chromium() else {
        println!("skipped: no chromium on the PATH (apt-get install chromium)");
        return;
    };
    let dir = corail();
    let shot = tempfile::tempdir().unwrap();
    let png = shot.path().join("report.png");
    let out = Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            &format!("--user-data-dir={}", shot.path().join("profile").display()),
            "--window-size=1400,4000",
            &format!("--screenshot={}", png.display()),
            &format!("file://{}", dir.join("report.html").display()),
        ])
        .output()
        .unwrap();
    assert!(
        png.is_file(),
        "{} wrote no screenshot: {}",
        browser.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let img = png::decode(&std::fs::read(&png).unwrap());
    assert_eq!((img.width, img.height), (1400, 4000));
    let (mut ink, mut dark, mut blue) = (0usize, 0usize, 0usize);
    let bands = 40;
    let mut inked_bands = vec![false; bands];
    for y in 0..img.height {
        for x in 0..img.width {
            let [r, g, b] = img.rgb(x, y);
            if r.min(g).min(b) < 230 {
                ink += 1;
                inked_bands[y * bands / img.height] = true;
            }
            if r.max(g).max(b) < 100 {
                dark += 1;
            }
            // the first series colour of the plots, #1f77b4
            if b > 140 && r < 80 && g > 90 && g < 150 {
                blue += 1;
            }
        }
    }
    let n = (img.width * img.height) as f64;
    assert!(
        ink as f64 > 0.03 * n,
        "only {ink} of {n} pixels are not white"
    );
    assert!(dark as f64 > 0.003 * n, "only {dark} dark pixels: no text?");
    assert!(
        blue > 2000,
        "only {blue} pixels of the curves' blue: no plots?"
    );
    let empty = inked_bands.iter().filter(|b| !**b).count();
    assert!(empty <= 4, "{empty} of {bands} horizontal bands are blank");
}

/// A PNG reader for the screenshot test: 8-bit RGB or RGBA, non-interlaced (what Chromium
/// writes), with its own inflate.
mod png {
    pub struct Image {
        pub width: usize,
        pub height: usize,
        channels: usize,
        data: Vec<u8>,
    }

    impl Image {
        pub fn rgb(&self, x: usize, y: usize) -> [u8; 3] {
            let i = (y * self.width + x) * self.channels;
            [self.data[i], self.data[i + 1], self.data[i + 2]]
        }
    }

    pub fn decode(file: &[u8]) -> Image {
        assert_eq!(&file[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
        let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]) as usize;
        let (mut pos, mut idat) = (8, Vec::new());
        let (mut width, mut height, mut channels) = (0, 0, 0);
        while pos + 8 <= file.len() {
            let len = be(&file[pos..]);
            let kind = &file[pos + 4..pos + 8];
            let body = &file[pos + 8..pos + 8 + len];
            match kind {
                b"IHDR" => {
                    width = be(body);
                    height = be(&body[4..]);
                    assert_eq!(body[8], 8, "bit depth");
                    channels = match body[9] {
                        2 => 3,
                        6 => 4,
                        c => panic!("colour type {c}"),
                    };
                    assert_eq!(body[12], 0, "interlaced");
                }
                b"IDAT" => idat.extend_from_slice(body),
                b"IEND" => break,
                _ => {}
            }
            pos += 12 + len;
        }
        // zlib: a two-byte header, deflate data, a checksum
        let raw = inflate(&idat[2..]);
        let stride = width * channels;
        assert!(raw.len() >= height * (stride + 1), "short image data");
        let mut data = vec![0u8; height * stride];
        for y in 0..height {
            let filter = raw[y * (stride + 1)];
            let line = &raw[y * (stride + 1) + 1..(y + 1) * (stride + 1)];
            for i in 0..stride {
                let a = if i >= channels {
                    data[y * stride + i - channels]
                } else {
                    0
                };
                let b = if y > 0 { data[(y - 1) * stride + i] } else { 0 };
                let c = if y > 0 && i >= channels {
                    data[(y - 1) * stride + i - channels]
                } else {
                    0
                };
                let pred = match filter {
                    0 => 0,
                    1 => a,
                    2 => b,
                    3 => u16::midpoint(u16::from(a), u16::from(b)) as u8,
                    4 => {
                        let p = i16::from(a) + i16::from(b) - i16::from(c);
                        let (pa, pb, pc) = (
                            (p - i16::from(a)).abs(),
                            (p - i16::from(b)).abs(),
                            (p - i16::from(c)).abs(),
                        );
                        if pa <= pb && pa <= pc {
                            a
                        } else if pb <= pc {
                            b
                        } else {
                            c
                        }
                    }
                    f => panic!("filter {f}"),
                };
                data[y * stride + i] = line[i].wrapping_add(pred);
            }
        }
        Image {
            width,
            height,
            channels,
            data,
        }
    }

    struct Bits<'a> {
        data: &'a [u8],
        pos: usize,
        buf: u32,
        n: u32,
    }

    impl Bits<'_> {
        fn get(&mut self, need: u32) -> u32 {
            while self.n < need {
                self.buf |= u32::from(self.data[self.pos]) << self.n;
                self.pos += 1;
                self.n += 8;
            }
            let v = self.buf & ((1u32 << need) - 1);
            self.buf >>= need;
            self.n -= need;
            v
        }
    }

    /// A canonical Huffman code: the number of codes of each length and the symbols in
    /// code order.
    struct Huffman {
        count: [u16; 16],
        symbol: Vec<u16>,
    }

    impl Huffman {
        fn new(lengths: &[u8]) -> Self {
            let mut count = [0u16; 16];
            for &l in lengths {
                count[l as usize] += 1;
            }
            count[0] = 0;
            let mut offs = [0u16; 16];
            for l in 1..15 {
                offs[l + 1] = offs[l] + count[l];
            }
            let mut symbol = vec![0u16; lengths.len()];
            for (s, &l) in lengths.iter().enumerate() {
                if l != 0 {
                    symbol[offs[l as usize] as usize] = s as u16;
                    offs[l as usize] += 1;
                }
            }
            Self { count, symbol }
        }

        fn decode(&self, bits: &mut Bits<'_>) -> usize {
            let (mut code, mut first, mut index) = (0i32, 0i32, 0i32);
            for len in 1..16 {
                code |= bits.get(1) as i32;
                let count = i32::from(self.count[len]);
                if code - count < first {
                    return self.symbol[(index + code - first) as usize] as usize;
                }
                index += count;
                first = (first + count) << 1;
                code <<= 1;
            }
            panic!("invalid Huffman code");
        }
    }

    const LBASE: [u16; 29] = [
        3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115,
        131, 163, 195, 227, 258,
    ];
    const LEXT: [u8; 29] = [
        0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0,
    ];
    const DBASE: [u16; 30] = [
        1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537,
        2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577,
    ];
    const DEXT: [u8; 30] = [
        0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12,
        13, 13,
    ];

    /// Raw deflate (RFC 1951): stored, fixed and dynamic blocks.
    fn inflate(data: &[u8]) -> Vec<u8> {
        let mut bits = Bits {
            data,
            pos: 0,
            buf: 0,
            n: 0,
        };
        let mut out: Vec<u8> = Vec::new();
        loop {
            let last = bits.get(1) == 1;
            match bits.get(2) {
                0 => {
                    bits.buf = 0;
                    bits.n = 0;
                    let p = bits.pos;
                    let len = usize::from(u16::from_le_bytes([data[p], data[p + 1]]));
                    out.extend_from_slice(&data[p + 4..p + 4 + len]);
                    bits.pos = p + 4 + len;
                }
                kind @ (1 | 2) => {
                    let (lit, dist) = if kind == 1 {
                        let mut l = [8u8; 288];
                        l[144..256].fill(9);
                        l[256..280].fill(7);
                        (Huffman::new(&l), Huffman::new(&[5u8; 30]))
                    } else {
                        let nlen = bits.get(5) as usize + 257;
                        let ndist = bits.get(5) as usize + 1;
                        let ncode = bits.get(4) as usize + 4;
                        const ORDER: [usize; 19] = [
                            16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15,
                        ];
                        let mut cl = [0u8; 19];
                        for &o in &ORDER[..ncode] {
                            cl[o] = bits.get(3) as u8;
                        }
                        let clh = Huffman::new(&cl);
                        let mut lengths: Vec<u8> = Vec::with_capacity(nlen + ndist);
                        while lengths.len() < nlen + ndist {
                            match clh.decode(&mut bits) {
                                s @ 0..=15 => lengths.push(s as u8),
                                16 => {
                                    let prev = *lengths.last().expect("a length to repeat");
                                    for _ in 0..3 + bits.get(2) {
                                        lengths.push(prev);
                                    }
                                }
                                17 => {
                                    let n = 3 + bits.get(3) as usize;
                                    lengths.extend(std::iter::repeat_n(0, n));
                                }
                                _ => {
                                    let n = 11 + bits.get(7) as usize;
                                    lengths.extend(std::iter::repeat_n(0, n));
                                }
                            }
                        }
                        (
                            Huffman::new(&lengths[..nlen]),
                            Huffman::new(&lengths[nlen..]),
                        )
                    };
                    loop {
                        let s = lit.decode(&mut bits);
                        match s {
                            0..=255 => out.push(s as u8),
                            256 => break,
                            _ => {
                                let k = s - 257;
                                let len =
                                    usize::from(LBASE[k]) + bits.get(u32::from(LEXT[k])) as usize;
                                let d = dist.decode(&mut bits);
                                let back =
                                    usize::from(DBASE[d]) + bits.get(u32::from(DEXT[d])) as usize;
                                let start = out.len() - back;
                                for i in 0..len {
                                    out.push(out[start + i]);
                                }
                            }
                        }
                    }
                }
                _ => panic!("invalid deflate block type"),
            }
            if last {
                return out;
            }
        }
    }
}
