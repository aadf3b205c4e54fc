//! Rectangles of texels: what a brush stroke touched, what must be uploaded.

/// An axis-aligned rectangle of texels, `x..x + width` × `y..y + height`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct TexelRect {
    /// First column.
    pub x: u32,
    /// First row.
    pub y: u32,
    /// Columns covered (0 = empty).
    pub width: u32,
    /// Rows covered (0 = empty).
    pub height: u32,
}

impl TexelRect {
    /// The whole `width × height` mask.
    pub fn full(width: u32, height: u32) -> Self {
        Self { x: 0, y: 0, width, height }
    }

    /// True when it covers no texel.
    pub fn is_empty(&self) -> bool {
        self.width == 0 || self.height == 0
    }

    /// Texels covered.
    pub fn area(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// The smallest rectangle covering both.
    pub fn union(self, other: Self) -> Self {
        if self.is_empty() {
            return other;
        }
        if other.is_empty() {
            return self;
        }
        let (x, y) = (self.x.min(other.x), self.y.min(other.y));
        let x_end = (self.x + self.width).max(other.x + other.width);
        let y_end = (self.y + self.height).max(other.y + other.height);
        Self { x, y, width: x_end - x, height: y_end - y }
    }

    /// The part inside a `width × height` mask.
    pub fn clamped(self, width: u32, height: u32) -> Self {
        let x = self.x.min(width);
        let y = self.y.min(height);
        Self { x, y, width: self.width.min(width - x), height: self.height.min(height - y) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_and_clamp() {
        let a = TexelRect { x: 2, y: 3, width: 4, height: 1 };
        let b = TexelRect { x: 0, y: 5, width: 1, height: 2 };
        assert_eq!(a.union(b), TexelRect { x: 0, y: 3, width: 6, height: 4 });
        assert_eq!(a.union(TexelRect::default()), a);
        assert_eq!(
            TexelRect { x: 6, y: 0, width: 9, height: 9 }.clamped(8, 4),
            TexelRect { x: 6, y: 0, width: 2, height: 4 }
        );
        assert!(TexelRect { x: 9, y: 0, width: 3, height: 3 }.clamped(8, 8).is_empty());
    }
}
