//! The Pareto front of trials scored on several objectives (all to maximise).

/// Whether `a` dominates `b`: at least as good everywhere and better somewhere.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x >= y) && a.iter().zip(b).any(|(x, y)| x > y)
}

/// Indices of the non-dominated points, in input order.
pub fn front(points: &[Vec<f64>]) -> Vec<usize> {
    (0..points.len()).filter(|&i| !points.iter().any(|p| dominates(p, &points[i]))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_non_dominated() {
        let points = vec![vec![1.0, 1.0], vec![2.0, 0.5], vec![0.5, 0.5], vec![1.0, 1.0], vec![0.0, 3.0]];
        assert_eq!(front(&points), vec![0, 1, 3, 4]);
        assert!(!dominates(&points[0], &points[3]));
    }
}
