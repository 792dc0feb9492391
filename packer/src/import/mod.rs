pub mod bvh;
pub mod mpfb;
