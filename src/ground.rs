//! The ground a flight ends on: a height above the ellipsoid (by default the launch site's), or a
//! terrain table of heights on a geodetic latitude-longitude grid, bilinear between its nodes and
//! held beyond its edges.

/// The ground.
#[derive(Debug, Clone, PartialEq)]
pub enum Ground {
    /// One height above the ellipsoid, m.
    Height(f64),
    /// A terrain table.
    Terrain(Terrain),
}

/// Heights on a grid of geodetic latitude and longitude.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    /// Geodetic latitudes of the rows, deg, strictly increasing.
    pub latitude_deg: Vec<f64>,
    /// Longitudes of the columns, deg, strictly increasing (within one turn).
    pub longitude_deg: Vec<f64>,
    /// Heights above the ellipsoid, m: one row per latitude, one value per longitude.
    pub height_m: Vec<Vec<f64>>,
}

impl Ground {
    /// The ground's height at geodetic latitude `lat_deg` and longitude `lon_deg`, m.
    #[inline]
    pub fn height_m(&self, lat_deg: f64, lon_deg: f64) -> f64 {
        match self {
            Ground::Height(h) => *h,
            Ground::Terrain(t) => t.height_m(lat_deg, lon_deg),
        }
    }

    /// The height where it is one everywhere.
    #[inline]
    pub fn constant(&self) -> Option<f64> {
        match self {
            Ground::Height(h) => Some(*h),
            Ground::Terrain(_) => None,
        }
    }
}

impl Terrain {
    /// The height at (`lat_deg`, `lon_deg`), m: bilinear in the cell that holds the point, the
    /// edge's values beyond the grid. The longitude is taken within half a turn of the grid's
    /// first column.
    pub fn height_m(&self, lat_deg: f64, lon_deg: f64) -> f64 {
        let first = self.longitude_deg[0];
        let lon = first + (lon_deg - first + 180.0).rem_euclid(360.0) - 180.0;
        let (i, fy) = crate::aero::bracket(&self.latitude_deg, lat_deg);
        let (j, fx) = crate::aero::bracket(&self.longitude_deg, lon);
        let h = &self.height_m;
        let at = |r: usize, c: usize| h[r][c];
        let (i1, j1) = (
            (i + 1).min(self.latitude_deg.len() - 1),
            (j + 1).min(self.longitude_deg.len() - 1),
        );
        let low = at(i, j) * (1.0 - fx) + at(i, j1) * fx;
        let high = at(i1, j) * (1.0 - fx) + at(i1, j1) * fx;
        low * (1.0 - fy) + high * fy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Terrain {
        // h = 100 + 10 lat + 2 lon: a plane, which bilinear interpolation holds exactly.
        let lats = vec![30.0, 31.0, 32.5];
        let lons = vec![130.0, 131.0, 133.0, 134.0];
        let height_m = lats
            .iter()
            .map(|la| lons.iter().map(|lo| 100.0 + 10.0 * la + 2.0 * lo).collect())
            .collect();
        Terrain {
            latitude_deg: lats,
            longitude_deg: lons,
            height_m,
        }
    }

    #[test]
    fn a_plane_is_interpolated_exactly_and_held_beyond_the_grid() {
        let t = grid();
        for (la, lo) in [(30.0, 130.0), (30.4, 132.2), (32.5, 134.0), (31.7, 133.9)] {
            let exact = 100.0 + 10.0 * la + 2.0 * lo;
            assert!((t.height_m(la, lo) - exact).abs() < 1e-12, "{la} {lo}");
        }
        // Beyond the edges, the edge's value.
        assert_eq!(t.height_m(29.0, 131.0), t.height_m(30.0, 131.0));
        assert_eq!(t.height_m(31.0, 140.0), t.height_m(31.0, 134.0));
        // A longitude a turn away is the same place.
        assert_eq!(t.height_m(31.0, 132.0 - 360.0), t.height_m(31.0, 132.0));
    }
}
