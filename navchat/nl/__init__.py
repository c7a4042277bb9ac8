"""Language: utterances to lifted LTLf and referring expressions; LTLf syntax."""
