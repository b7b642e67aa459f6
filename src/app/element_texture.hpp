// Per-element lookup textures (the region mask, the deviation colours): one texel per CAD element,
// `width` texels a row, read in the shaders with texelFetch. Shared upload and bind.
#pragma once

#include <epoxy/gl.h>

namespace plumbline::app {

// Uploads width x rows texels of `format` (GL_RED or GL_RGBA bytes) into `texture` as
// `internal_format`, without mip-maps: texelFetch of level 0 needs a complete texture, which
// NEAREST without mips is.
inline void UploadElementTexture(GLuint texture, GLint internal_format, GLenum format, int width,
                                 int rows, const void* texels) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, width, rows, 0, format, GL_UNSIGNED_BYTE, texels);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

// Binds `texture` to texture unit `unit`, leaving unit 0 active.
inline void BindElementTexture(GLuint texture, int unit) {
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, texture);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace plumbline::app
