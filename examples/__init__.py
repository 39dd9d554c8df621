"""The book's programs, one module each; installed as ``tinygl.examples`` so `tinygl run NAME` finds them."""
