//! Draw the course's figures: `cargo run --release --example course -- [CHAPTER ...]`
//! (all chapters when none is given) writes docs/course/figures/chNN.png from the run of
//! each chapter's scene, and prints the numbers the chapter quotes.

mod lab;

use lab::{lab, root, Figure, CHAPTERS};

fn main() -> Result<(), String> {
    let chapters: Vec<usize> = match std::env::args().skip(1).collect::<Vec<_>>() {
        args if args.is_empty() => (0..CHAPTERS).collect(),
        args => args
            .iter()
            .map(|a| {
                a.parse()
                    .ok()
                    .filter(|n| *n < CHAPTERS)
                    .ok_or(format!("{a}: a chapter is 0..{}", CHAPTERS - 1))
            })
            .collect::<Result<_, _>>()?,
    };
    let figures = root().join("docs/course/figures");
    let scratch = std::env::temp_dir().join(format!("hvi-dem-course-{}", std::process::id()));
    std::fs::create_dir_all(&figures).map_err(|e| e.to_string())?;
    for n in chapters {
        let l = lab(n, &scratch);
        let path = figures.join(format!("ch{n:02}.png"));
        match l.figure {
            Figure::Chart(c) => c.write_png(&path, (900, 560)).map_err(|e| e.to_string())?,
            Figure::RunPicture(p) => {
                std::fs::copy(&p, &path).map_err(|e| format!("{}: {e}", p.display()))?;
            }
        }
        for (k, v) in &l.answers {
            println!("{k}\t{v}");
        }
        println!("wrote {}", path.display());
    }
    std::fs::remove_dir_all(&scratch).ok();
    Ok(())
}
