//! The .fmu archive: written with fixed time stamps (the same inputs give the
//! same bytes) and atomically (a test never sees a half-written FMU).

use std::collections::BTreeMap;
use std::fs;
use std::io::{Read as _, Write as _};
use std::path::Path;

/// Writes `entries` (archive path, contents) as a zip file at `path`.
pub fn write_archive(path: &Path, entries: &[(String, Vec<u8>)]) {
    let tmp = path.with_extension(format!("fmu.{}.tmp", std::process::id()));
    let file = fs::File::create(&tmp).unwrap_or_else(|e| panic!("create {}: {e}", tmp.display()));
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::DEFAULT)
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .expect("zip: start file");
        zip.write_all(bytes).expect("zip: write");
    }
    zip.finish().expect("zip: finish");
    fs::rename(&tmp, path).expect("move the FMU into place");
}

fn entries(path: &Path) -> Result<BTreeMap<String, Vec<u8>>, String> {
    let file = fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = BTreeMap::new();
    for i in 0..zip.len() {
        let mut f = zip
            .by_index(i)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let name = f.name().map_err(|e| format!("{}: {e}", path.display()))?;
        out.insert(name.into_owned(), bytes);
    }
    Ok(out)
}

/// One FMU with the binaries of several one-platform FMUs of the same model:
/// every file outside `binaries/` (modelDescription.xml with its GUID, the
/// documentation) must be the same in all of them, and no platform folder
/// may come twice.
pub fn merge(inputs: &[&Path], output: &Path) -> Result<(), String> {
    let mut merged: BTreeMap<String, Vec<u8>> = BTreeMap::new();
    let mut first: Option<&Path> = None;
    for &input in inputs {
        let files = entries(input)?;
        let common = |m: &BTreeMap<String, Vec<u8>>| {
            m.iter()
                .filter(|(k, _)| !k.starts_with("binaries/"))
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect::<BTreeMap<_, _>>()
        };
        if let Some(first) = first {
            if common(&files) != common(&merged) {
                return Err(format!(
                    "{} and {} differ outside binaries/ (another model description or GUID): \
                     build them from the same sources",
                    first.display(),
                    input.display()
                ));
            }
        } else {
            first = Some(input);
        }
        for (name, bytes) in files {
            if name.starts_with("binaries/") && merged.contains_key(&name) {
                return Err(format!("{name} is in more than one input"));
            }
            merged.insert(name, bytes);
        }
    }
    if first.is_none() {
        return Err("no input FMUs".into());
    }
    let mut list: Vec<(String, Vec<u8>)> = merged.into_iter().collect();
    // modelDescription.xml first, as the one-platform FMUs have it.
    list.sort_by_key(|(name, _)| name != "modelDescription.xml");
    write_archive(output, &list);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmu(dir: &Path, name: &str, xml: &str, binary: &str) -> std::path::PathBuf {
        let path = dir.join(name);
        write_archive(
            &path,
            &[
                ("modelDescription.xml".into(), xml.as_bytes().to_vec()),
                (binary.into(), b"\x7fELF".to_vec()),
            ],
        );
        path
    }

    #[test]
    fn merge_joins_platforms_and_refuses_another_model_or_a_second_copy() {
        let dir = std::env::temp_dir().join(format!("fmu-pack-merge-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let linux = fmu(&dir, "a.fmu", "<a/>", "binaries/linux64/M.so");
        let win = fmu(&dir, "b.fmu", "<a/>", "binaries/win64/M.dll");
        let other = fmu(&dir, "c.fmu", "<b/>", "binaries/win64/M.dll");
        let out = dir.join("out.fmu");

        merge(&[&linux, &win], &out).unwrap();
        let files = entries(&out).unwrap();
        let names: Vec<&str> = files.keys().map(String::as_str).collect();
        assert_eq!(
            names,
            [
                "binaries/linux64/M.so",
                "binaries/win64/M.dll",
                "modelDescription.xml"
            ]
        );
        assert!(merge(&[&linux, &other], &out)
            .unwrap_err()
            .contains("differ outside binaries/"));
        assert!(merge(&[&win, &win], &out)
            .unwrap_err()
            .contains("more than one input"));
        fs::remove_dir_all(&dir).unwrap();
    }
}
