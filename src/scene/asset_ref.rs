//! A reference to a model or image the scene shows: shared (never copied)
//! and compared by content. One type serves every kind of asset — an
//! imported model, a normal map, and room for material maps — so a new
//! kind is one [`Asset`] impl, not another hand-written reference.

use std::sync::Arc;

/// What an asset tells the references to it.
pub trait Asset {
    /// Its content key (the default names no asset).
    type Key: Copy + Default + PartialEq + std::fmt::Debug;
    /// The reference's name in debug output (`ModelRef`, `NormalMapRef`).
    const KIND: &'static str;
    /// The key of its content: equal keys, the same content.
    fn content_key(&self) -> Self::Key;
    /// Its name, for messages (the file's name).
    fn asset_name(&self) -> &str;
}

/// The asset a scene field shows, if any: none until a file is loaded.
/// Two are equal when they hold the same content (the same key).
pub struct AssetRef<T: Asset>(Option<Arc<T>>);

impl<T: Asset> AssetRef<T> {
    /// A reference to `asset`.
    pub fn new(asset: Arc<T>) -> Self {
        Self(Some(asset))
    }

    /// The asset, if one is loaded.
    pub fn get(&self) -> Option<&Arc<T>> {
        self.0.as_ref()
    }

    /// The content key of the asset held (the key's default for none).
    pub fn key(&self) -> T::Key {
        self.0.as_ref().map_or_else(T::Key::default, |asset| asset.content_key())
    }
}

impl<T: Asset> Default for AssetRef<T> {
    fn default() -> Self {
        Self(None)
    }
}

impl<T: Asset> Clone for AssetRef<T> {
    fn clone(&self) -> Self {
        Self(self.0.clone())
    }
}

impl<T: Asset> PartialEq for AssetRef<T> {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl<T: Asset> std::fmt::Debug for AssetRef<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Some(asset) => write!(f, "{}({}, {:?})", T::KIND, asset.asset_name(), asset.content_key()),
            None => write!(f, "{}(none)", T::KIND),
        }
    }
}
