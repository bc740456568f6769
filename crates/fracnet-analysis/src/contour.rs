//! Contours as chains of points.

/// Orders points into a chain: from the leftmost, always to the nearest
/// unvisited point.
pub fn order_chain(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    if pts.is_empty() {
        return pts;
    }
    let start = (0..pts.len())
        .min_by(|&a, &b| pts[a][0].total_cmp(&pts[b][0]))
        .expect("non-empty");
    pts.swap(0, start);
    for k in 1..pts.len() {
        let last = pts[k - 1];
        let next = (k..pts.len())
            .min_by(|&a, &b| {
                let da = (pts[a][0] - last[0]).powi(2) + (pts[a][1] - last[1]).powi(2);
                let db = (pts[b][0] - last[0]).powi(2) + (pts[b][1] - last[1]).powi(2);
                da.total_cmp(&db)
            })
            .expect("k < len");
        pts.swap(k, next);
    }
    pts
}
