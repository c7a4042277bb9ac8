"""The dialogue and batch logic over :class:`navchat.api.Navigator`, with no terminal code.

The terminal (prompts, colours, exit codes) is :mod:`navchat.cli`'s.
"""
