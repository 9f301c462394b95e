"""Parser of OpenFOAM ASCII files (FoamFile header, lists, boundary dictionaries).

Comments (``//`` and ``/* */``) are blanked out with their line breaks kept, so every error can
name the file and the line. Only what ``polyMesh`` files use is understood: ``N ( … )`` and
``N{value}`` lists of labels, vectors and faces, ``faceCompactList``, and the list of patch
dictionaries of ``boundary``; files may be gzip-compressed.
"""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np

from aajet.mesh.core import MeshError

_COMMENT_RE = re.compile(r'"(?:[^"\\\n]|\\.)*"|//[^\n]*|/\*.*?\*/', re.S)
_HEADER_RE = re.compile(r"\bFoamFile\s*\{([^{}]*)\}")
_ENTRY_RE = re.compile(r"(\w+)\s+([^;]*);")
_INT_RE = re.compile(r"\s*(\d+)\s*([({])")
_FACE_RE = re.compile(r"\s*(\d+)\s*\(([^()]*)\)")
_TOKEN_RE = re.compile(r'"[^"]*"|[(){};]|[^\s(){};"]+')


class FoamFile:
    """One polyMesh file: comment-free text, FoamFile header entries and start of the body.

    Parameters
    ----------
    path : Path
        The file; ``path.gz`` is read instead when only the compressed file exists.

    Raises
    ------
    MeshError
        If the file is missing, not text, or not in ASCII format.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        if path.exists():
            raw = path.read_bytes()
        elif path.with_name(path.name + ".gz").exists():
            self.path = path.with_name(path.name + ".gz")
            raw = gzip.decompress(self.path.read_bytes())
        else:
            raise MeshError(f"{path}: file not found")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise MeshError(
                f"{self.path}: not a text file (binary OpenFOAM format is not supported; "
                "convert with `foamFormatConvert` after setting `writeFormat ascii`)"
            ) from exc

        def keep_strings(m: re.Match) -> str:
            s = m.group(0)
            return s if s.startswith('"') else "\n" * s.count("\n")

        self.text = _COMMENT_RE.sub(keep_strings, text)
        self.header: dict[str, str] = {}
        self.body_start = 0
        m = _HEADER_RE.search(self.text)
        if m:
            self.header = {k: v.strip().strip('"') for k, v in _ENTRY_RE.findall(m.group(1))}
            self.body_start = m.end()
        fmt = self.header.get("format", "ascii")
        if fmt != "ascii":
            raise MeshError(
                f"{self.path}: format {fmt!r} is not supported; only ASCII polyMesh files are "
                "read (run `foamFormatConvert` with `writeFormat ascii`)"
            )

    def line(self, pos: int) -> int:
        """1-based line number of a character position."""
        return self.text.count("\n", 0, pos) + 1

    def error(self, pos: int, what: str) -> MeshError:
        """A MeshError naming this file and the line of character position ``pos``."""
        return MeshError(f"{self.path}, line {self.line(pos)}: {what}")

    def list_start(self, pos: int) -> tuple[int, str, int]:
        """Parse ``N (`` or ``N {`` at ``pos``: (N, bracket, position after the bracket)."""
        m = _INT_RE.match(self.text, pos)
        if not m:
            nxt = len(self.text) - len(self.text[pos:].lstrip())
            raise self.error(nxt, "expected a list 'N ( ... )'")
        return int(m.group(1)), m.group(2), m.end()

    def labels(self, pos: int) -> tuple[np.ndarray, int]:
        """A labelList at ``pos``: (values int64, position after the list)."""
        n, bracket, start = self.list_start(pos)
        close = "}" if bracket == "{" else ")"
        end = self.text.find(close, start)
        if end < 0:
            raise self.error(start, f"list of {n} labels is not closed with {close!r}")
        body = self.text[start:end]
        if "(" in body:
            raise self.error(start + body.index("("), "unexpected '(' in a list of labels")
        tokens = body.split()
        try:
            values = np.array(tokens, dtype=np.int64)
        except ValueError:
            bad = next(t for t in tokens if not re.fullmatch(r"-?\d+", t))
            raise self.error(start + body.index(bad), f"{bad!r} is not an integer label") from None
        if bracket == "{":  # uniform list N{value}
            if values.size != 1:
                raise self.error(start, "uniform list N{value} must hold one value")
            values = np.full(n, values[0], dtype=np.int64)
        elif values.size != n:
            raise self.error(start, f"list announces {n} labels but holds {values.size}")
        return values, end + 1

    def vectors(self) -> np.ndarray:
        """The vectorField of the body (points)."""
        n, bracket, start = self.list_start(self.body_start)
        if bracket != "(":
            raise self.error(start, "expected '(' after the number of points")
        end = self.text.rfind(")")
        body = self.text[start:end]
        n_groups = body.count("(")
        tokens = body.replace("(", " ").replace(")", " ").split()
        try:
            values = np.array(tokens, dtype=np.float64)
        except ValueError:
            values = None
        if values is None or n_groups != n or values.size != 3 * n or body.count(")") != n:
            # slow path: find the first malformed vector and report its line
            pos, k = 0, 0
            vec = re.compile(r"\s*\(([^()]*)\)")
            while k < n:
                m = vec.match(body, pos)
                if not m:
                    raise self.error(start + pos, f"point {k}: expected '(x y z)'")
                parts = m.group(1).split()
                try:
                    if len(parts) != 3:
                        raise ValueError
                    [float(p) for p in parts]
                except ValueError:
                    raise self.error(start + m.start(1), f"point {k}: bad vector") from None
                pos, k = m.end(), k + 1
            if body[pos:].strip():
                raise self.error(start + pos, f"more than the announced {n} points")
            raise self.error(start, "malformed list of points")
        return values.reshape(n, 3)

    def faces(self) -> tuple[np.ndarray, np.ndarray]:
        """The faceList (or faceCompactList) of the body: (offsets, point labels)."""
        if self.header.get("class") == "faceCompactList":
            offsets, pos = self.labels(self.body_start)
            points, _ = self.labels(pos)
            if offsets.size == 0 or offsets[0] != 0 or offsets[-1] != points.size:
                raise self.error(self.body_start, "faceCompactList offsets do not match the labels")
            return offsets, points
        n, bracket, start = self.list_start(self.body_start)
        if bracket != "(":
            raise self.error(start, "expected '(' after the number of faces")
        sizes = np.empty(n, dtype=np.int64)
        chunks: list[str] = []
        pos = start
        text = self.text
        for k in range(n):
            m = _FACE_RE.match(text, pos)
            if not m:
                raise self.error(pos + 1, f"face {k}: expected 'n(p0 p1 ...)'")
            sizes[k] = int(m.group(1))
            chunks.append(m.group(2))
            pos = m.end()
        rest = text[pos:].lstrip()
        if not rest.startswith(")"):
            raise self.error(pos + 1, f"expected ')' after the {n} faces")
        joined = " ".join(chunks).split()
        try:
            labels = np.array(joined, dtype=np.int64)
        except ValueError:
            bad = next(t for t in joined if not t.isdigit())
            raise self.error(text.find(bad, start), f"{bad!r} is not a point label") from None
        offsets = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(sizes, out=offsets[1:])
        if offsets[-1] != labels.size:
            counts = np.array([len(c.split()) for c in chunks])
            k = int(np.argmax(counts != sizes))
            pos, m = start, None
            for _ in range(k + 1):
                m = _FACE_RE.match(text, pos)
                pos = m.end()
            raise self.error(
                m.start(2), f"face {k} announces {sizes[k]} points but lists {counts[k]}"
            )
        return offsets, labels

    def boundary(self) -> list[tuple[str, dict[str, list[str]], int]]:
        """The patch dictionaries: (name, {key: value tokens}, line) for each patch."""
        toks = [(m.group(0), m.start()) for m in _TOKEN_RE.finditer(self.text, self.body_start)]
        i = 0

        def expect(tok: str) -> None:
            nonlocal i
            if i >= len(toks) or toks[i][0] != tok:
                pos = toks[i][1] if i < len(toks) else len(self.text)
                got = toks[i][0] if i < len(toks) else "end of file"
                raise self.error(pos, f"expected {tok!r}, got {got!r}")
            i += 1

        n_patches = None
        if toks and toks[0][0].isdigit():
            n_patches = int(toks[0][0])
            i = 1
        expect("(")
        patches = []
        while i < len(toks) and toks[i][0] != ")":
            name, pos = toks[i]
            i += 1
            expect("{")
            entries: dict[str, list[str]] = {}
            while i < len(toks) and toks[i][0] != "}":
                key, kpos = toks[i]
                i += 1
                if i < len(toks) and toks[i][0] == "{":  # sub-dictionary: keep its tokens
                    value, depth = [], 0
                    while i < len(toks):
                        t = toks[i][0]
                        depth += (t == "{") - (t == "}")
                        value.append(t)
                        i += 1
                        if depth == 0:
                            break
                    entries[key] = value
                    continue
                value, depth = [], 0
                while i < len(toks) and not (depth == 0 and toks[i][0] == ";"):
                    t = toks[i][0]
                    depth += (t in ("(", "{")) - (t in (")", "}"))
                    value.append(t)
                    i += 1
                if i >= len(toks):
                    raise self.error(kpos, f"entry {key!r} of patch {name!r} is not closed by ';'")
                entries[key] = value
                i += 1
            expect("}")
            patches.append((name, entries, self.line(pos)))
        expect(")")
        if n_patches is not None and n_patches != len(patches):
            raise self.error(
                self.body_start, f"announces {n_patches} patches but holds {len(patches)}"
            )
        return patches
