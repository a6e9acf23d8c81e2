"""The docs name files that exist (issue 26: a newcomer follows them).

Every backquoted repository path in the Markdown docs (docs/*.md, README.md, the READMEs under
verification/ and tests/) exists, as written or relative to core/ (the developer guide names files
by room, `io/run_layout.h`), with `{h,cpp}` expanded; every relative link reaches a file and every
`#anchor` into a Markdown file a heading of it; and the developer guide's room table lists exactly
the folders of core/. Placeholders (`<name>`, `*`, `$VAR`) and generated outputs without a folder
(`run.h5`, `summary.csv`) are not paths and are skipped. The code's comments cite files too (the
repository's own only): every such path in a `//` comment of the C++ sources exists as well.
"""
import os
import pathlib
import re

ROOT = pathlib.Path(os.environ.get("DEPOSTRESS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
TOP = ("core", "tests", "docs", "verification", "fem_reference", "python", "scripts", "paper_figures", "examples",
       "meshes", "cmake", ".ci")
ROOMS = sorted(p.name for p in (ROOT / "core").iterdir() if p.is_dir())


def doc_files():
    files = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]
    files += sorted((ROOT / "verification").glob("*/README.md")) + sorted((ROOT / "tests").glob("*/README.md"))
    return files


def prose(text):
    """The text outside fenced code blocks (a diagram's boxes are not paths)."""
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


def expand(token):
    m = re.search(r"\{([^}]*)\}", token)
    return [token[: m.start()] + alt + token[m.end():] for alt in m.group(1).split(",")] if m else [token]


def repo_paths(text):
    """Backquoted tokens that name a file or folder of the repository."""
    for m in re.finditer(r"`([^`\n]+)`", prose(text)):
        token = m.group(1).strip().rstrip(":,.")
        if "/" not in token or re.search(r"[\s<>*$=()]|://", token) or token.startswith(("/", "build", "~")):
            continue
        if token.split("/")[0] not in TOP + tuple(ROOMS):
            continue
        yield token


def missing_paths(text, root=ROOT):
    return [c for t in repo_paths(text) for c in expand(t)
            if not (root / c).exists() and not (root / "core" / c).exists()]


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    h = re.sub(r"[`*_]", lambda m: "_" if m.group(0) == "_" else "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", h).replace(" ", "-")


def anchors(text):
    return {slug(m.group(1)) for m in re.finditer(r"^#+\s+(.*)$", prose(text), flags=re.M)}


def broken_links(path, text):
    """The links of `text` (the file at `path`) that reach no file, or no heading of it."""
    out = []
    for m in re.finditer(r"\]\(([^)\s]+)\)", prose(text)):
        target = m.group(1)
        if "://" in target or target.startswith("mailto:"):
            continue
        file, _, anchor = target.partition("#")
        dest = path.parent / file
        if file and not dest.exists():
            out.append(target)
        elif anchor and (not file or dest.suffix == ".md"):
            if anchor not in anchors(dest.read_text() if file else text):
                out.append(target + " (no such heading)")
    return out


def comment_paths(text):
    """File paths (with an extension) in the `//` comments of C++ source text."""
    for line in text.splitlines():
        at = line.find("//")
        if at < 0:
            continue
        for m in re.finditer(r"([A-Za-z_][\w.{},-]*(?:/[\w.{},-]+)+\.(?:h|cpp|md|py|toml|sh|cmake|csv))", line[at:]):
            if m.group(1).split("/")[0] in TOP + tuple(ROOMS):
                yield m.group(1)


def test_code_comments_cite_files_that_exist():
    sources = [p for d in ("core", "fem_reference", "python/src", "tests") for p in sorted((ROOT / d).rglob("*"))
               if p.suffix in (".h", ".cpp")]
    bad = [f"{f.relative_to(ROOT)}: {c}" for f in sources for t in comment_paths(f.read_text(errors="replace"))
           for c in expand(t) if not any((base / c).exists() for base in (ROOT, ROOT / "core", f.parent))]
    assert not bad, "paths cited in code comments that do not exist:\n" + "\n".join(bad)


def test_every_backquoted_repository_path_exists():
    bad = [f"{f.relative_to(ROOT)}: `{p}`" for f in doc_files() for p in missing_paths(f.read_text())]
    assert not bad, "paths named in the docs that do not exist:\n" + "\n".join(bad)


def test_every_relative_link_and_anchor_resolves():
    bad = [f"{f.relative_to(ROOT)}: ({t})" for f in doc_files() for t in broken_links(f, f.read_text())]
    assert not bad, "links in the docs that lead nowhere:\n" + "\n".join(bad)


def test_the_room_table_lists_the_folders_of_core():
    guide = (ROOT / "docs" / "developer.md").read_text()
    table = set(re.findall(r"^\| `([a-z_]+)/` \|", guide, flags=re.M))
    assert set(ROOMS) <= table, f"rooms of core/ missing from the developer guide's table: {set(ROOMS) - table}"
    extra = table - set(ROOMS) - {"fem_reference"}
    assert not extra, f"rooms in the developer guide's table that core/ does not have: {extra}"


def test_the_checker_sees_a_missing_path_and_a_broken_link():
    # The checker itself: a renamed file, a room-relative path, a brace pair, a placeholder; a
    # heading with code in it, a missing heading, a missing file, a heading of another doc.
    text = ("`core/io/run_layout.h`, `io/run_writer.{h,cpp}`, `verification/<name>/`, "
            "`core/io/no_such_file.cpp`, `substrate/gone.{h,cpp}`")
    assert missing_paths(text) == ["core/io/no_such_file.cpp", "substrate/gone.h", "substrate/gone.cpp"]
    assert list(comment_paths('x = "a/b.h";  // see io/run_layout.h and docs/developer.md, not x/y.h\n')) == [
        "io/run_layout.h", "docs/developer.md"]
    # The planted document and the missing one are named in parts, so that no file of the repo
    # cites a document that does not exist.
    doc = ROOT / "docs" / ("planted_doc" + ".md")
    gone = "no_such_doc" + ".md"
    text = ("# A title, with `code`\n[ok](#a-title-with-code) [bad](#no-title) [gone](" + gone + ") "
            "[there](developer.md#add-a-substrate-model) [not there](developer.md#add-a-kitchen)\n")
    assert broken_links(doc, text) == ["#no-title (no such heading)", gone, "developer.md#add-a-kitchen (no such heading)"]
