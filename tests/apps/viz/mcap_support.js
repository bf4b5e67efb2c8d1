// Reading tauguard's MCAP files with the reference libraries: @mcap/core (indexed reader),
// fzstd / lz4js (decompression, independent of the C++ writer's libzstd / liblz4) and the
// omgidl libraries (@foxglove/omgidl-parser, @foxglove/omgidl-serialization) for the CDR.
'use strict';
const fs = require('node:fs');
const { McapIndexedReader } = require('@mcap/core');
const fzstd = require('fzstd');
const lz4 = require('lz4js');
const { parseIDL } = require('@foxglove/omgidl-parser');
const { MessageReader } = require('@foxglove/omgidl-serialization');

/// A random-access readable over a file, as @mcap/core's indexed reader wants it.
function fileReadable(path) {
  const fd = fs.openSync(path, 'r');
  const size = fs.fstatSync(fd).size;
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      fs.readSync(fd, buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
    close: () => fs.closeSync(fd),
  };
}

const decompressHandlers = {
  zstd: (data, size) => {
    const out = fzstd.decompress(data);
    if (BigInt(out.byteLength) !== size) throw new Error('zstd chunk size mismatch');
    return out;
  },
  lz4: (data, size) => {
    const out = lz4.decompress(data, Number(size));
    return out instanceof Uint8Array ? out : Uint8Array.from(out);
  },
};

async function openMcap(path) {
  const readable = fileReadable(path);
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  return { reader, close: readable.close };
}

/// One omgidl MessageReader per schema id.
function decoders(reader) {
  const out = new Map();
  for (const [id, schema] of reader.schemasById) {
    if (schema.encoding !== 'omgidl') continue;
    const text = new TextDecoder().decode(schema.data);
    out.set(id, new MessageReader(schema.name, parseIDL(text)));
  }
  return out;
}

/// Decodes a CDR message of channel \p channelId.
function decoderFor(reader, decs, channelId) {
  const ch = reader.channelsById.get(channelId);
  const dec = decs.get(ch.schemaId);
  if (!dec) throw new Error(`channel ${ch.topic}: no omgidl schema`);
  return (data) => dec.readMessage(data);
}

module.exports = { openMcap, decoders, decoderFor };
