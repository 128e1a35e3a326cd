"""The polar-table CSV the lifting line reads (components.geometry.airfoils.PolarTable: columns
alpha [deg], cl, cd, cm, ...): converged points only, with the others and the settings as comments."""
from __future__ import annotations

import csv

from components.airfoil.tables import TABLE_COLUMNS


def write_table_csv(rows: list[dict], handle, header: dict | None = None) -> None:
    """The lifting-line table: converged points only; failures and settings as '#' comments."""
    for key, value in (header or {}).items():
        handle.write(f"# {key}: {value}\n")
    for row in rows:
        if not row["converged"]:
            handle.write(f"# not converged, left out: alpha {row['alpha_deg']:g} re {row.get('re', '')} "
                         f"mach {row.get('mach', '')}: {row['message']}\n")
    writer = csv.writer(handle)
    writer.writerow(TABLE_COLUMNS)
    for row in rows:
        if row["converged"]:
            values = {**row, "alpha": row["alpha_deg"]}
            writer.writerow([f"{float(values[c]):.6g}" for c in TABLE_COLUMNS])
