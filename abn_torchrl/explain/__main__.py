"""``python -m abn_torchrl.explain``: the explanation-quality report (:mod:`abn_torchrl.faithfulness`)."""

from abn_torchrl.faithfulness import main

main()
