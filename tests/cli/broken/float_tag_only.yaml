# Breaks: a file holding only 'name: !!float' (an IndexError in the YAML builder).
name: !!float
