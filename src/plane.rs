//! A 2-D array of pixels whose first element sits at a given (column, row).
//!
//! The sub-mask planes extend `W` columns and rows before the image (see
//! [`crate::shared::submask`]); the GPU buffers use the same layout, so a plane read
//! back from the GPU compares element for element with its CPU twin.

/// Row-major pixels covering columns `origin_column..origin_column + width`
/// and rows `origin_row..origin_row + height`.
#[derive(Clone, Debug, PartialEq)]
pub struct Plane<T> {
    pub origin_column: i64,
    pub origin_row: i64,
    pub width: usize,
    pub height: usize,
    pub data: Vec<T>,
}

impl<T: Copy> Plane<T> {
    pub fn new(width: usize, height: usize, data: Vec<T>) -> Plane<T> {
        Plane::with_origin(0, 0, width, height, data)
    }

    pub fn with_origin(
        origin_column: i64,
        origin_row: i64,
        width: usize,
        height: usize,
        data: Vec<T>,
    ) -> Plane<T> {
        assert_eq!(
            data.len(),
            width * height,
            "plane data does not match its size"
        );
        Plane {
            origin_column,
            origin_row,
            width,
            height,
            data,
        }
    }

    pub fn filled(origin_column: i64, origin_row: i64, width: usize, height: usize, v: T) -> Self {
        Plane::with_origin(
            origin_column,
            origin_row,
            width,
            height,
            vec![v; width * height],
        )
    }

    fn index(&self, column: i64, row: i64) -> usize {
        let c = (column - self.origin_column) as usize;
        let r = (row - self.origin_row) as usize;
        debug_assert!(
            c < self.width && r < self.height,
            "({column}, {row}) outside plane"
        );
        r * self.width + c
    }

    /// The element at (column, row), which must lie inside the plane.
    pub fn get(&self, column: i64, row: i64) -> T {
        self.data[self.index(column, row)]
    }

    pub fn set(&mut self, column: i64, row: i64, v: T) {
        let i = self.index(column, row);
        self.data[i] = v;
    }

    /// The element nearest to (column, row): borders replicate outward.
    pub fn get_clamped(&self, column: i64, row: i64) -> T {
        let c = column.clamp(
            self.origin_column,
            self.origin_column + self.width as i64 - 1,
        );
        let r = row.clamp(self.origin_row, self.origin_row + self.height as i64 - 1);
        self.get(c, r)
    }

    pub fn contains(&self, column: i64, row: i64) -> bool {
        let c = column - self.origin_column;
        let r = row - self.origin_row;
        c >= 0 && r >= 0 && (c as usize) < self.width && (r as usize) < self.height
    }

    /// Every (column, row) of the plane in memory order.
    pub fn coordinates(&self) -> impl Iterator<Item = (i64, i64)> + '_ {
        (0..self.height as i64).flat_map(move |r| {
            (0..self.width as i64).map(move |c| (c + self.origin_column, r + self.origin_row))
        })
    }

    pub fn map<U: Copy>(&self, f: impl Fn(T) -> U) -> Plane<U> {
        Plane {
            origin_column: self.origin_column,
            origin_row: self.origin_row,
            width: self.width,
            height: self.height,
            data: self.data.iter().map(|&v| f(v)).collect(),
        }
    }
}
