"""
A catalogue
===========

:func:`luxkit.catalog` reads every photometric file under a folder into one pandas table,
one row per file (the figures of ``luxkit info --json``); here the repository's sample
files, drawn as efficacy against flux. Each IES sample has an EULUMDAT twin written from
the same distribution, so the two rows of a pair must agree.
"""

from pathlib import Path

import matplotlib.pyplot as plt

import luxkit

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"
table = luxkit.catalog(DATA / "ies_samples")
print(table[["path", "format", "luminaire_flux_lm", "efficacy_lm_per_w"]].to_string(index=False))

fig, ax = plt.subplots(figsize=(7, 4))
for fmt, rows in table.groupby("format"):
    ax.scatter(rows["luminaire_flux_lm"], rows["efficacy_lm_per_w"], label=fmt, s=60)
for _, row in table[table["format"] == "ies"].iterrows():
    ax.annotate(Path(row["path"]).stem, (row["luminaire_flux_lm"], row["efficacy_lm_per_w"]),
                textcoords="offset points", xytext=(6, 4))
ax.set_xlabel("luminaire flux (lm)")
ax.set_ylabel("efficacy (lm/W)")
ax.legend()
ax.grid(alpha=0.3)

flux = table.assign(stem=table["path"].map(lambda p: Path(p).stem)).pivot_table(
    index="stem", columns="format", values="luminaire_flux_lm")
print((flux["ldt"] / flux["ies"]).round(4).to_string())
assert ((flux["ldt"] / flux["ies"] - 1).abs() < 0.01).all()
