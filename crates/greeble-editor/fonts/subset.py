#!/usr/bin/env python3
"""Writes the editor's two symbol fonts: the glyphs of egui's emoji fonts
that the editor and egui's own widgets draw, and nothing else.

egui's `default_fonts` embed Noto Emoji (419 kB) and emoji-icon-font
(324 kB) whole, about 450 kB of the gzipped download, for the few dozen
symbols the interface uses (menu arrows, warning signs, the bin, the theme
switch). The editor ships Ubuntu Light and Hack as egui does, whole (every
Latin, Greek and Cyrillic name an artist types still shows), and these two
subsets behind them (`fonts.rs`); emoji an artist types in a name show as
a box. The test `every_symbol_the_editor_draws_has_a_glyph`
fails when a string of the editor uses a symbol that no shipped font has:
add it to SYMBOLS and run this again.

Run from the repository root (needs `pip install fonttools`):

    python3 crates/greeble-editor/fonts/subset.py

The sources are the fonts of the `epaint_default_fonts` crate that
Cargo.lock pins, read from Cargo's registry (run any cargo build first).
"""

import glob
import os
import sys

from fontTools import subset
from fontTools.ttLib import TTFont

VERSION = "0.36.2"

# What the editor's own strings draw (crates/greeble-editor/src) and what
# egui 0.36's widgets draw (menus, theme switch, warnings, colour picker,
# keyboard-shortcut names, settings panels), beyond what Ubuntu Light and
# Hack have (both shipped whole). egui's Mac modifier signs ⌃ and ⌥ are in
# none of its fonts, so not here either.
SYMBOLS = (
    "→⏴⏵⏶⏷▣▶◀⚠✖🗑"  # the editor's: arrows, folding, frames, gallery paging, warnings, delete
    "◻"  # egui's box for a character no font has (from Noto Emoji, as with egui's fonts)
    "⇧⌘⬆⬇⬍⟲⟳⮨"  # egui: shortcut names, sizes, reset
    "☀🌙💻⚙✒❤☝"  # egui: theme switch and style panels
    "📋🔍📊📥🔃🔄🔠🔥🖱🖼🎨🐛📏🎑🐧"  # egui: copy, search, debug and settings panels
    "\ue618\ue61f\ue624\ue625\uf8ff"  # egui: platform logos of emoji-icon-font
)

# Each subset: the egui font it is cut from, and the file written beside this script.
SUBSETS = [
    ("NotoEmoji-Regular.ttf", "NotoEmoji-GreebleSubset.ttf", "Noto Emoji Greeble Subset"),
    ("emoji-icon-font.ttf", "EmojiIcon-GreebleSubset.ttf", "Emoji Icon Greeble Subset"),
]


def source_dir():
    pattern = os.path.expanduser(f"~/.cargo/registry/src/*/epaint_default_fonts-{VERSION}/fonts")
    found = glob.glob(pattern)
    if not found:
        sys.exit(f"no {pattern}: run a cargo build of the editor first")
    return found[0]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    source = source_dir()
    covered = set()
    for whole in ("Ubuntu-Light.ttf", "Hack-Regular.ttf"):
        covered |= set(TTFont(os.path.join(source, whole)).getBestCmap())
    wanted = {ord(c) for c in SYMBOLS} - covered
    missing = set(wanted)
    for name, out_name, family in SUBSETS:
        font = TTFont(os.path.join(source, name))
        have = sorted(wanted & set(font.getBestCmap()))
        missing -= set(have)
        options = subset.Options()
        options.layout_features = ["*"]
        options.name_IDs = ["*"]
        options.notdef_outline = True
        subsetter = subset.Subsetter(options)
        subsetter.populate(unicodes=have)
        subsetter.subset(font)
        # A modified font goes by a name of its own (the OFL's and good practice).
        for record in font["name"].names:
            if record.nameID in (1, 3, 4, 16):
                record.string = family
            elif record.nameID == 6:
                record.string = family.replace(" ", "")
        out = os.path.join(here, out_name)
        font.save(out)
        print(f"{out_name}: {len(have)} glyphs, {os.path.getsize(out)} bytes")
    if missing:
        sys.exit("no font has " + " ".join(f"U+{c:04X}" for c in sorted(missing)))


if __name__ == "__main__":
    main()
