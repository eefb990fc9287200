"""Neighbour lists for the MPS kernel unit tests: background cells of the list radius over the points' bounding
box, then mps.kernels.neighbours.build_list -- the model's own list, without the model."""

from __future__ import annotations

from mps.kernels import neighbours as kn


def neighbour_lists(x, z, r_list, re, width, n_rows=None):
    """(ptr, nbr, n): rows for the first ``n_rows`` particles (all by default), neighbours within ``r_list``,
    number density n at radius ``re``; ``width`` is build_list's slot width per row."""
    x0, z0 = x.min() - r_list, z.min() - r_list
    ncx = int((x.max() - x0) / r_list) + 2
    ncz = int((z.max() - z0) / r_list) + 2
    cell = kn.cell_index(x, z, x0, z0, r_list, ncx, ncz)
    order, start = kn.counting_sort(cell, ncx * ncz)
    rows = x.shape[0] if n_rows is None else n_rows
    return kn.build_list(x, z, cell, order, start, ncx, ncz, r_list, width, rows, re)[:3]


def interactions(x, z, r_list, re, width):
    """(ptr, nbr, iptr, inbr, iw): the neighbour list of :func:`neighbour_lists` and its interaction list of
    radius ``re`` (pairs within r_e with their weights, what the pressure-stage kernels take)."""
    ptr, nbr, _ = neighbour_lists(x, z, r_list, re, width)
    return (ptr, nbr) + kn.interaction_list(x, z, ptr, nbr, re)
