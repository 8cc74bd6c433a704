"""The stress suite: scenes at the edges of float32 and of the models, each judged against its
closed form (`cases.py`, `run.py`), the self-intersection rate of ray offsets against scale
(`selfhits.py`), and the `renderer stress` command (`cli.py`)."""
