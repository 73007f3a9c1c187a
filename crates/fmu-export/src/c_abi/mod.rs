pub(crate) mod arrays;
