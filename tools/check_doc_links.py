#!/usr/bin/python3
"""Checks that every relative link and image in README.md and docs/*.md resolves.

Usage: /usr/bin/python3 tools/check_doc_links.py [ROOT]   (ROOT: the checkout, default: this
script's parent's parent). For each Markdown link or image `[text](target)` / `![alt](target)`
outside code blocks and code spans whose target is not a URL (http:, https:, mailto:), the file
it names (relative to the page) must exist, and a `#fragment` must name a heading of that page
(GitHub's anchors: lower case, punctuation dropped, spaces to hyphens, -1, -2 for repeats).
Prints one line per broken link (page:line: target: reason) and exits 1 if there is any, else 0.
"""
import pathlib
import re
import sys

LINK = re.compile(r'!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
FENCE = re.compile(r'^\s*(```|~~~)')
CODE_SPAN = re.compile(r'(`+)(?:(?!\1).)+?\1')


def slug(heading):
    text = re.sub(r'<[^>]+>', '', heading).strip().lower()
    text = re.sub(r'[^\w\- ]', '', text)  # \w keeps Unicode letters and digits, as GitHub does
    return text.replace(' ', '-')


def lines_outside_code(path):
    in_fence = False
    for number, line in enumerate(path.read_text(encoding='utf-8').split('\n'), 1):
        if FENCE.match(line):
            in_fence = not in_fence
            continue
        if not in_fence:
            yield number, line


def anchors(path, cache={}):
    if path not in cache:
        seen, found = {}, set()
        for _, line in lines_outside_code(path):
            m = re.match(r'^#{1,6}\s+(.*?)\s*#*\s*$', line)
            if m:
                base = slug(m.group(1))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else f'{base}-{n}')
        cache[path] = found
    return cache[path]


def main():
    default = pathlib.Path(__file__).parent.parent
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else default).resolve()
    pages = [root / 'README.md'] + sorted((root / 'docs').glob('*.md'))
    broken = 0
    checked = 0
    for page in pages:
        if not page.exists():
            continue
        for number, line in lines_outside_code(page):
            for m in LINK.finditer(CODE_SPAN.sub('', line)):
                target = m.group(1)
                if re.match(r'^[a-zA-Z][a-zA-Z0-9+.-]*:', target):
                    continue  # a URL
                checked += 1
                file_part, _, fragment = target.partition('#')
                dest = (page.parent / file_part).resolve() if file_part else page.resolve()
                where = f'{page.relative_to(root)}:{number}: {target}'
                if not dest.exists():
                    print(f'{where}: no such file')
                    broken += 1
                elif fragment and dest.suffix == '.md' and fragment not in anchors(dest):
                    print(f'{where}: no heading with anchor #{fragment} in {dest.relative_to(root)}')
                    broken += 1
    print(f'{checked} relative links in {len(pages)} pages, {broken} broken')
    return 1 if broken else 0


if __name__ == '__main__':
    sys.exit(main())
