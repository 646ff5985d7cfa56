//! The ground track as KML (OGC KML 2.2), which Google Earth opens: the trajectory as a line at its
//! altitude and a placemark per event. KML wants geodetic latitude and height above the WGS84
//! ellipsoid, so the geocentric samples are converted.

use crate::dynamics::spherical;
use crate::earth;
use crate::flight::Flight;

use super::escape;

fn coordinate(radius_m: f64, latitude_rad: f64, longitude_deg: f64) -> String {
    let (lat, h) = earth::geocentric_to_geodetic(radius_m, latitude_rad);
    let lon = earth::wrap_longitude_deg(longitude_deg);
    format!("{lon:.6},{:.6},{h:.1}", lat.to_degrees())
}

/// The KML document of a flight.
pub fn kml(name: &str, flight: &Flight) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n");
    out.push_str(&format!("<name>{}</name>\n", escape(name)));
    out.push_str("<Style id=\"track\"><LineStyle><color>ff0000ff</color><width>3</width></LineStyle></Style>\n");
    out.push_str("<Placemark><name>trajectory</name><styleUrl>#track</styleUrl>\n");
    out.push_str("<LineString><extrude>0</extrude><tessellate>1</tessellate><altitudeMode>absolute</altitudeMode><coordinates>\n");
    for s in &flight.tracker.samples {
        out.push_str(&coordinate(
            s.radius_m,
            s.geocentric_latitude_deg.to_radians(),
            s.longitude_deg,
        ));
        out.push('\n');
    }
    out.push_str("</coordinates></LineString></Placemark>\n");
    for e in &flight.events {
        out.push_str(&format!(
            "<Placemark><name>{}</name><description>t = {:.2} s, altitude {:.3} km</description><Point><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></Point></Placemark>\n",
            escape(&e.name),
            e.time_s,
            e.altitude_m / 1e3,
            coordinate(e.state[spherical::R], e.state[spherical::LAT], e.state[spherical::LON].to_degrees())
        ));
    }
    for l in &flight.landings {
        let e = &l.event;
        out.push_str(&format!(
            "<Placemark><name>{} lands</name><description>{:.0} kg, released at t = {:.2} s, {} at t = {:.2} s, downrange {:.3} km</description><Point><altitudeMode>clampToGround</altitudeMode><coordinates>{}</coordinates></Point></Placemark>\n",
            escape(&l.name),
            l.mass_kg,
            l.release_time_s,
            l.status.as_str(),
            l.time_s,
            l.downrange_m / 1e3,
            coordinate(e.state[spherical::R], e.state[spherical::LAT], e.state[spherical::LON].to_degrees())
        ));
    }
    out.push_str("</Document>\n</kml>\n");
    out
}
