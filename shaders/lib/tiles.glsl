// Tile geometry shared by tile_pack, tile_change and tile_compact: tile t is column
// t % u_tilesX and row t / u_tilesX of u_tileSize² pixels (smaller in the last column
// and row); each tile owns a slot of u_tileSize² * 3 / 2 words in the packed buffers,
// its w * h * 3 half floats (RGB, row-major) first, zeros after them.
#ifndef PF_LIB_TILES_GLSL
#define PF_LIB_TILES_GLSL

uniform uint u_width;
uniform uint u_height;
uniform uint u_tileSize;  // even, so a slot is a whole number of words
uniform uint u_tilesX;
uniform uint u_tileCount;

uint tileSlotWords() { return u_tileSize * u_tileSize * 3u / 2u; }

// (tx, ty, w, h) of tile t.
uvec4 tileRect(uint t) {
    uint tx = t % u_tilesX, ty = t / u_tilesX;
    return uvec4(tx, ty, min(u_tileSize, u_width - tx * u_tileSize), min(u_tileSize, u_height - ty * u_tileSize));
}

// Words of a tile's wire data: w * h * 3 halfs rounded up to whole words.
uint tileDataWords(uvec4 r) { return (r.z * r.w * 3u + 1u) / 2u; }

#endif
