//! VTK XML unstructured grid (ASCII `.vtu`, VTK file formats, "XML File
//! Formats"): the housing mesh with nodal vectors (mode shapes) and element
//! scalars (stresses), for ParaView.

use herringbone_structure::outcome::Grid;
use std::fmt::Write;

/// The `.vtu` text of `grid` with point vectors and cell scalars. Cells are
/// `VTK_TETRA` (10) or `VTK_QUADRATIC_TETRA` (24); our tet10 mid-edge order
/// (0,1),(1,2),(2,0),(0,3),(1,3),(2,3) is VTK's.
pub fn vtu(
    grid: &Grid,
    point_vectors: &[(&str, &[[f64; 3]])],
    cell_scalars: &[(&str, &[f64])],
) -> String {
    let ne = grid.cells();
    let nn = grid.nodes_per_cell;
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>");
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
        grid.points.len(),
        ne
    );
    s.push_str("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for p in &grid.points {
        let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
    }
    s.push_str("</DataArray></Points>\n<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for el in grid.connectivity.chunks(nn.max(1)) {
        let line: Vec<String> = el.iter().map(|n| n.to_string()).collect();
        let _ = writeln!(s, "{}", line.join(" "));
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for e in 0..ne {
        let _ = write!(s, "{} ", (e + 1) * nn);
    }
    s.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    let t = if nn == 10 { 24 } else { 10 };
    for _ in 0..ne {
        let _ = write!(s, "{t} ");
    }
    s.push_str("\n</DataArray></Cells>\n<PointData>\n");
    for (name, v) in point_vectors {
        let _ = writeln!(s, "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">");
        for p in v.iter() {
            let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
        }
        s.push_str("</DataArray>\n");
    }
    s.push_str("</PointData>\n<CellData>\n");
    for (name, v) in cell_scalars {
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
        );
        for x in v.iter() {
            let _ = write!(s, "{x:e} ");
        }
        s.push_str("\n</DataArray>\n");
    }
    s.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_tet_with_a_vector_and_a_scalar() {
        let g = Grid {
            points: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            nodes_per_cell: 4,
            connectivity: vec![0, 1, 2, 3],
        };
        let u = [[0.0, 0.0, 1.0]; 4];
        let s = vtu(&g, &[("u", &u)], &[("vm", &[2.5])]);
        assert!(s.contains("NumberOfPoints=\"4\" NumberOfCells=\"1\""));
        assert!(s.contains("0 1 2 3\n"));
        assert!(s.contains("Name=\"u\" NumberOfComponents=\"3\""));
        assert!(s.contains("2.5e0 "));
        assert!(s.contains("\n10 \n"));
        assert!(s.ends_with("</VTKFile>\n"));
    }
}
