"""The paraphrase grounding benchmark: work orders in users' words (see __main__)."""
