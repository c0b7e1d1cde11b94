#!/usr/bin/env python3
"""Writes a tiny GGUF chat model for the real-server tests: llama architecture, random
weights (seeded), 2 layers, n_embd 64, a byte-level GPT-2 tokenizer (the 256 bytes, a few
merges and the chatml control tokens). It knows nothing, but schema-constrained decoding
makes its answers fit the plan schema anyway, so the tests see a real server's wire format,
grammar and timing, and a model that writes nonsense plans. Nothing is downloaded.

Run with an interpreter that has `gguf` and `numpy` (the local-LLM virtual environment).
"""
import argparse
import sys

import numpy as np
import gguf

N_EMBD = 64
N_LAYER = 2
N_HEAD = 4
N_FF = 128
N_CTX = 8192
CHATML = ("{% for message in messages %}<|im_start|>{{ message['role'] }}\n"
          "{{ message['content'] }}<|im_end|>\n{% endfor %}"
          "{% if add_generation_prompt %}<|im_start|>assistant\n{% endif %}")


def byte_symbols():
    """GPT-2's reversible map from bytes to printable characters (bytes_to_unicode)."""
    printable = (list(range(ord("!"), ord("~") + 1)) + list(range(ord("¡"), ord("¬") + 1))
                 + list(range(ord("®"), ord("ÿ") + 1)))
    codes = list(printable)
    extra = 0
    for b in range(256):
        if b not in printable:
            printable.append(b)
            codes.append(256 + extra)
            extra += 1
    return {b: chr(c) for b, c in zip(printable, codes)}


def vocabulary():
    symbols = byte_symbols()
    tokens = [symbols[b] for b in range(256)]
    merges = []
    for left, right in (('"', ':'), ('"', ','), ('{', '"'), (':', '"'), ('"', '}')):
        merges.append(f"{symbols[ord(left)]} {symbols[ord(right)]}")
        tokens.append(symbols[ord(left)] + symbols[ord(right)])
    types = [gguf.TokenType.NORMAL] * len(tokens)
    specials = ["<|endoftext|>", "<|im_start|>", "<|im_end|>"]
    tokens += specials
    types += [gguf.TokenType.CONTROL] * len(specials)
    return tokens, types, merges, {name: tokens.index(name) for name in specials}


def write(path, seed):
    rng = np.random.default_rng(seed)
    tokens, types, merges, special = vocabulary()
    n_vocab = len(tokens)
    writer = gguf.GGUFWriter(path, "llama")
    writer.add_name("adm-tiny-random")
    writer.add_context_length(N_CTX)
    writer.add_embedding_length(N_EMBD)
    writer.add_block_count(N_LAYER)
    writer.add_feed_forward_length(N_FF)
    writer.add_head_count(N_HEAD)
    writer.add_head_count_kv(N_HEAD)
    writer.add_rope_dimension_count(N_EMBD // N_HEAD)
    writer.add_layer_norm_rms_eps(1e-5)
    writer.add_file_type(gguf.LlamaFileType.ALL_F32)
    writer.add_tokenizer_model("gpt2")
    writer.add_tokenizer_pre("gpt-2")
    writer.add_token_list(tokens)
    writer.add_token_types(types)
    writer.add_token_merges(merges)
    writer.add_bos_token_id(special["<|endoftext|>"])
    writer.add_eos_token_id(special["<|im_end|>"])
    writer.add_add_bos_token(False)
    writer.add_chat_template(CHATML)

    def tensor(name, *shape):
        writer.add_tensor(name, rng.normal(0.0, 0.02, size=shape).astype(np.float32))

    def ones(name, n):
        writer.add_tensor(name, np.ones(n, dtype=np.float32))

    # numpy shape (rows, cols) is GGUF ne {cols, rows}: token_embd is {n_embd, n_vocab}.
    tensor("token_embd.weight", n_vocab, N_EMBD)
    for i in range(N_LAYER):
        ones(f"blk.{i}.attn_norm.weight", N_EMBD)
        for part in ("attn_q", "attn_k", "attn_v", "attn_output"):
            tensor(f"blk.{i}.{part}.weight", N_EMBD, N_EMBD)
        ones(f"blk.{i}.ffn_norm.weight", N_EMBD)
        tensor(f"blk.{i}.ffn_gate.weight", N_FF, N_EMBD)
        tensor(f"blk.{i}.ffn_up.weight", N_FF, N_EMBD)
        tensor(f"blk.{i}.ffn_down.weight", N_EMBD, N_FF)
    ones("output_norm.weight", N_EMBD)
    tensor("output.weight", n_vocab, N_EMBD)
    writer.write_header_to_file()
    writer.write_kv_data_to_file()
    writer.write_tensors_to_file()
    writer.close()


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("path")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args(argv[1:])
    write(args.path, args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
