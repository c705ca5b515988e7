"""Mutations of photometric texts for the fuzz tests (readers, writers and the CLI)."""

from __future__ import annotations

import random


def ies_mutations(text: str, rng: random.Random, n: int):
    """``n`` mutated copies of an IES text: truncated, tokens replaced, a line deleted."""
    tokens = text.split(" ")
    for _ in range(n):
        kind = rng.randrange(4)
        if kind == 0:
            yield text[: rng.randrange(len(text))]
        elif kind == 1:
            t = list(tokens)
            t[rng.randrange(len(t))] = rng.choice(["abc", "", "-", "1e999", "nan", "[X]", "1_0"])
            yield " ".join(t)
        elif kind == 2:
            t = list(tokens)
            i = rng.randrange(len(t))
            t[i] = str(rng.choice([0, -1, 1, 2, 3, 99999, 10 ** 9]))
            yield " ".join(t)
        else:
            lines = text.splitlines()
            if len(lines) > 2:
                del lines[rng.randrange(len(lines))]
            yield "\n".join(lines)


def ldt_mutation(rng, text):
    """One mutated copy of an EULUMDAT text: truncated, a token or count replaced, ..."""
    if not text:
        return text
    kind = rng.randrange(5)
    if kind == 0:  # truncate
        return text[:rng.randrange(len(text) + 1)]
    lines = text.split("\n")
    if kind == 1:  # a random token -> text
        i = rng.randrange(len(lines))
        toks = lines[i].split()
        word = rng.choice(["abc", "", "1e999", "-5", "nan", "0", "1,2,3", "--", "1e-999",
                           "99999999999999999999", "\x00"])
        if toks:
            toks[rng.randrange(len(toks))] = word
            lines[i] = " ".join(toks)
        else:
            lines[i] = word
        return "\n".join(lines)
    if kind == 2:  # change Mc (line 4) or Ng (line 6) or Isym (line 3) or n (line 26)
        i = rng.choice([2, 3, 5, 25])
        if i < len(lines):
            lines[i] = str(rng.choice([0, -1, 1, 2, 3, 4, 5, 7, 13, 36, 10 ** 12,
                                       rng.randrange(200)]))
        return "\n".join(lines)
    if kind == 3:  # delete or duplicate a line
        i = rng.randrange(len(lines))
        if rng.random() < 0.5:
            del lines[i]
        else:
            lines.insert(i, lines[i])
        return "\n".join(lines)
    # replace a random character
    i = rng.randrange(len(text))
    return text[:i] + rng.choice(" \n,.-+eE0\r\t;x") + text[i + 1:]
