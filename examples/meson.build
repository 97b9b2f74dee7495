# examples/meson.build — filled below
